// One grammar for every section of a config file: a table of the section's
// keys saying how each is read from JSON, written back and range-checked,
// with every error naming "<section>.<key>" as the file spells it.
//
//   egads::ConfigTable<RunConfig> env("env");
//   env.Number("desired_speed_mps", [](RunConfig& c) -> double& { return c.env.reward.desired_speed_mps; },
//              {0, 100, /*lo_open=*/true});
//   env.Integer("history", [](RunConfig& c) -> int& { return c.env.obs.history; }, {1, 32});
//   env.Read(j["env"], &config);   // unknown key, wrong type, out of range -> ConfigError("env.<key>", value, expected)
//   nlohmann::json out = env.Write(config);
//   env.Validate(config);          // every field in range, e.g. the defaults (a test does this per table)
//
// A member accessor returns a reference into the struct; the table never
// keeps one. Fields with their own conversion (an enum spelled as a string,
// a comma list) use Custom(). Check() adds a cross-field rule to the field
// added last (e.g. d_behind_m < obs_range_m).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "egads/common/error.h"

namespace egads {

struct ConfigRange {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // (lo, hi] instead of [lo, hi]
};

template <typename S>
class ConfigTable {
 public:
  // Returns "" when the value is acceptable, else what was expected.
  using Rule = std::function<std::string(const S&)>;

  explicit ConfigTable(std::string section) : section_(std::move(section)) {}

  std::string Key(const std::string& key) const { return section_ + "." + key; }

  // An integer member (int, int64_t) in [lo, hi]; `allowed`, when given, is the
  // whole set of accepted values (e.g. 64 or 128).
  template <typename Int, typename Access>
  ConfigTable& Integer(const char* key, Access access, ConfigRange range, std::vector<int64_t> allowed = {}) {
    static_assert(std::is_integral_v<Int>);
    const std::string name = Key(key);
    const std::string expected = allowed.empty() ? RangeText("an integer in ", range) : AllowedText(allowed);
    auto in_range = [range, allowed](int64_t v) {
      if (!allowed.empty()) return std::find(allowed.begin(), allowed.end(), v) != allowed.end();
      return InRange(static_cast<double>(v), range);
    };
    fields_.push_back(
        {key,
         [=](const nlohmann::json& v, S* s) {
           if (!v.is_number_integer()) throw ConfigError(name, v.dump(), expected);
           const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t(std::numeric_limits<int64_t>::max())
                                                    : true;
           if (!fits || !in_range(v.get<int64_t>())) throw ConfigError(name, v.dump(), expected);
           access(*s) = static_cast<Int>(v.get<int64_t>());
         },
         [=](const S& s) { return nlohmann::json(access(const_cast<S&>(s))); },
         [=](const S& s) {
           const int64_t v = access(const_cast<S&>(s));
           if (!in_range(v)) throw ConfigError(name, std::to_string(v), expected);
         },
         {}});
    return *this;
  }
  template <typename Int>
  ConfigTable& Integer(const char* key, Int S::*member, ConfigRange range, std::vector<int64_t> allowed = {}) {
    return Integer<Int>(key, [member](S& s) -> Int& { return s.*member; }, range, std::move(allowed));
  }

  // A finite number in the range.
  template <typename Access>
  ConfigTable& Number(const char* key, Access access, ConfigRange range) {
    const std::string name = Key(key), expected = RangeText("a number in ", range);
    fields_.push_back({key,
                       [=](const nlohmann::json& v, S* s) {
                         if (!v.is_number() || !InRange(v.get<double>(), range))
                           throw ConfigError(name, v.dump(), expected);
                         access(*s) = v.get<double>();
                       },
                       [=](const S& s) { return nlohmann::json(access(const_cast<S&>(s))); },
                       [=](const S& s) {
                         const double v = access(const_cast<S&>(s));
                         if (!InRange(v, range)) throw ConfigError(name, FormatValue(v), expected);
                       },
                       {}});
    return *this;
  }
  ConfigTable& Number(const char* key, double S::*member, ConfigRange range) {
    return Number(key, [member](S& s) -> double& { return s.*member; }, range);
  }

  // A string; `choices`, when given, is the whole set of accepted values.
  template <typename Access>
  ConfigTable& String(const char* key, Access access, std::vector<std::string> choices = {}) {
    const std::string name = Key(key), expected = choices.empty() ? "a string" : ChoiceText(choices);
    auto ok = [choices](const std::string& v) {
      return choices.empty() || std::find(choices.begin(), choices.end(), v) != choices.end();
    };
    fields_.push_back({key,
                       [=](const nlohmann::json& v, S* s) {
                         if (!v.is_string() || !ok(v.get<std::string>())) throw ConfigError(name, v.dump(), expected);
                         access(*s) = v.get<std::string>();
                       },
                       [=](const S& s) { return nlohmann::json(access(const_cast<S&>(s))); },
                       [=](const S& s) {
                         const std::string& v = access(const_cast<S&>(s));
                         if (!ok(v)) throw ConfigError(name, v, expected);
                       },
                       {}});
    return *this;
  }

  template <typename Access>
  ConfigTable& Bool(const char* key, Access access) {
    const std::string name = Key(key);
    fields_.push_back({key,
                       [=](const nlohmann::json& v, S* s) {
                         if (!v.is_boolean()) throw ConfigError(name, v.dump(), "true or false");
                         access(*s) = v.get<bool>();
                       },
                       [=](const S& s) { return nlohmann::json(access(const_cast<S&>(s))); }, [](const S&) {}, {}});
    return *this;
  }

  // A field with its own conversion. read throws ConfigError naming Key(key).
  ConfigTable& Custom(const char* key, std::function<void(const nlohmann::json&, S*)> read,
                      std::function<nlohmann::json(const S&)> write, std::function<void(const S&)> validate = {}) {
    fields_.push_back({key, std::move(read), std::move(write), validate ? validate : [](const S&) {}, {}});
    return *this;
  }

  // A rule over the whole struct for the field added last, checked after
  // every field was read (and by Validate).
  ConfigTable& Check(Rule rule) {
    fields_.back().rules.push_back(std::move(rule));
    return *this;
  }

  // Reads the keys present in `section` into *out; the others keep their
  // values. Unknown keys, wrong types and out-of-range values throw.
  void Read(const nlohmann::json& section, S* out) const {
    if (!section.is_object()) throw ConfigError(section_, section.dump(), "a JSON object");
    for (auto it = section.begin(); it != section.end(); ++it) {
      const Field* f = Find(it.key());
      if (f == nullptr) throw ConfigError(Key(it.key()), it.value().dump(), "a known key (" + KeyList() + ")");
      f->read(it.value(), out);
    }
    CheckRules(*out);
  }

  // Every field, in table order.
  nlohmann::json Write(const S& s) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Field& f : fields_) j[f.key] = f.write(s);
    return j;
  }

  // Every field in range and every rule met.
  void Validate(const S& s) const {
    for (const Field& f : fields_) f.validate(s);
    CheckRules(s);
  }

  std::string KeyList() const {
    std::string out;
    for (const Field& f : fields_) out += (out.empty() ? "" : ", ") + f.key;
    return out;
  }

 private:
  struct Field {
    std::string key;
    std::function<void(const nlohmann::json&, S*)> read;
    std::function<nlohmann::json(const S&)> write;
    std::function<void(const S&)> validate;
    std::vector<Rule> rules;
  };

  const Field* Find(const std::string& key) const {
    for (const Field& f : fields_)
      if (f.key == key) return &f;
    return nullptr;
  }
  void CheckRules(const S& s) const {
    for (const Field& f : fields_)
      for (const Rule& rule : f.rules)
        if (std::string expected = rule(s); !expected.empty()) {
          const nlohmann::json v = f.write(s);
          throw ConfigError(Key(f.key), v.is_string() ? v.get<std::string>() : v.dump(), expected);
        }
  }

  static bool InRange(double v, const ConfigRange& r) {
    return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
  }
  static std::string RangeText(const char* what, const ConfigRange& r) {
    std::ostringstream os;
    os << what << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << "]";
    return os.str();
  }
  static std::string AllowedText(const std::vector<int64_t>& allowed) {
    std::vector<std::string> choices;
    for (int64_t v : allowed) choices.push_back(std::to_string(v));
    return ChoiceText(choices);
  }
  static std::string ChoiceText(const std::vector<std::string>& choices) {
    std::string out;
    for (size_t i = 0; i < choices.size(); ++i) out += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    return out;
  }

  std::string section_;
  std::vector<Field> fields_;
};

}  // namespace egads
