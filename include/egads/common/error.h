// Error types and checks shared by every subsystem.
//
//   EGADS_CHECK(x.rows() == 3, "x must have 3 rows, got " << x.rows());
//   throw egads::IoError(path, "a SUMO .net.xml file");
//   throw egads::ConfigError("env.max_steps", "-3", "an integer >= 1");
//
// Three channels (docs/architecture.md, "Conventions"): programmer errors (EGADS_CHECK, with
// file:line), I/O errors (path + what was expected) and config errors
// (key, bad value, allowed range). The CLI maps IoError and ConfigError to
// exit code 2.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace egads {

// Base of all errors egads throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad user input: a file that is missing or malformed.
class IoError : public Error {
 public:
  IoError(const std::string& path, const std::string& expected, const std::string& detail = "")
      : Error(path + ": expected " + expected + (detail.empty() ? "" : " (" + detail + ")")) {}
  // An IoError's whole message, as another process reported it (RunInChild).
  struct Message {};
  IoError(Message, const std::string& what) : Error(what) {}
};

// Bad user input: a config key, CLI flag or argument with a bad value.
class ConfigError : public Error {
 public:
  ConfigError(const std::string& key, const std::string& value, const std::string& allowed)
      : Error(key + " = '" + value + "' is invalid: expected " + allowed) {}
  // A ConfigError's whole message, as another process reported it (RunInChild).
  struct Message {};
  ConfigError(Message, const std::string& what) : Error(what) {}
};

// Failure inside the simulator (libsumo), with the call and context.
class SimError : public Error {
 public:
  using Error::Error;
};

// A number as error messages show it ("0.1", "1e-07", "inf"), for the
// value part of a ConfigError.
inline std::string FormatValue(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A number with a fixed count of decimals ("3.14"), for tables.
inline std::string FormatFixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace egads

// Programmer error: the condition must hold; the message names the bad value.
#define EGADS_CHECK(cond, msg)                                                         \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      std::ostringstream egads_check_os_;                                              \
      egads_check_os_ << __FILE__ << ":" << __LINE__ << ": check failed: " #cond ": " \
                      << msg;                                                          \
      throw std::logic_error(egads_check_os_.str());                                  \
    }                                                                                  \
  } while (0)
