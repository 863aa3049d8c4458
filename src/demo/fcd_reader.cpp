#include "egads/demo/fcd_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "egads/common/error.h"

namespace egads::demo {

FcdReader::FcdReader(std::string path) : path_(std::move(path)), buffer_(1 << 20) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) throw IoError(path_, "a readable SUMO FCD file", std::strerror(errno));
}

FcdReader::~FcdReader() {
  if (file_) std::fclose(file_);
}

int FcdReader::Peek() {
  if (pos_ == end_) {
    end_ = std::fread(buffer_.data(), 1, buffer_.size(), file_);
    pos_ = 0;
    bytes_ += static_cast<long long>(end_);
    if (end_ == 0) return EOF;
  }
  return static_cast<unsigned char>(buffer_[pos_]);
}

int FcdReader::Get() {
  int c = Peek();
  if (c == EOF) return EOF;
  ++pos_;
  if (c == '\n') ++line_;
  return c;
}

void FcdReader::Fail(long line, const std::string& expected) const {
  throw IoError(path_ + ":" + std::to_string(line), expected);
}

void FcdReader::SkipUntil(const char* terminator) {
  const size_t n = std::strlen(terminator);
  const long start = line_;
  size_t matched = 0;
  while (matched < n) {
    int c = Get();
    if (c == EOF) Fail(start, std::string("'") + terminator + "' before the end of the file (truncated file)");
    matched = c == terminator[matched] ? matched + 1 : (c == terminator[0] ? 1 : 0);
  }
}

namespace {
bool IsSpace(int c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string Unescape(const std::string& s) {
  if (s.find('&') == std::string::npos) return s;
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    bool replaced = false;
    if (s[i] == '&')
      for (const auto& [name, c] : kEntities)
        if (s.compare(i, std::strlen(name), name) == 0) {
          out += c, i += std::strlen(name) - 1, replaced = true;
          break;
        }
    if (!replaced) out += s[i];
  }
  return out;
}
}  // namespace

bool FcdReader::NextTag(Tag* tag) {
  for (;;) {
    int c = Get();
    if (c == EOF) return false;
    if (c != '<') continue;  // text between elements
    tag->line = line_;
    if (Peek() == '?') {
      SkipUntil("?>");
      continue;
    }
    if (Peek() == '!') {
      Get();
      if (Peek() == '-') {
        SkipUntil("-->");
      } else {
        SkipUntil(">");  // <!DOCTYPE ...>
      }
      continue;
    }
    tag->name.clear();
    tag->attributes.clear();
    tag->closing = Peek() == '/';
    if (tag->closing) Get();
    tag->self_closing = false;
    while ((c = Peek()) != EOF && !IsSpace(c) && c != '>' && c != '/') tag->name += static_cast<char>(Get());
    for (;;) {
      while (IsSpace(Peek())) Get();
      c = Get();
      if (c == EOF) Fail(tag->line, "the end of <" + tag->name + "> (truncated file)");
      if (c == '>') return true;
      if (c == '/') {
        if (Get() != '>') Fail(line_, "'/>' closing <" + tag->name + ">");
        tag->self_closing = true;
        return true;
      }
      std::string key(1, static_cast<char>(c));
      while ((c = Peek()) != EOF && c != '=' && !IsSpace(c) && c != '>') key += static_cast<char>(Get());
      while (IsSpace(Peek())) Get();
      if (Peek() == EOF) Fail(tag->line, "the end of <" + tag->name + "> (truncated file)");
      if (Get() != '=') Fail(line_, "'=' after attribute '" + key + "' of <" + tag->name + ">");
      while (IsSpace(Peek())) Get();
      if (Peek() == EOF) Fail(tag->line, "the end of <" + tag->name + "> (truncated file)");
      const int quote = Get();
      if (quote != '"' && quote != '\'') Fail(line_, "a quoted value for attribute '" + key + "'");
      std::string value;
      while ((c = Get()) != quote) {
        if (c == EOF) Fail(tag->line, "the end of attribute '" + key + "' (truncated file)");
        value += static_cast<char>(c);
      }
      tag->attributes.emplace_back(std::move(key), Unescape(value));
    }
  }
}

const std::string* FcdReader::Find(const Tag& tag, const char* name) const {
  for (const auto& [k, v] : tag.attributes)
    if (k == name) return &v;
  return nullptr;
}

double FcdReader::Number(const Tag& tag, const char* name, bool required, double fallback) const {
  const std::string* v = Find(tag, name);
  if (!v) {
    if (required) Fail(tag.line, std::string("attribute '") + name + "' on <" + tag.name + ">");
    return fallback;
  }
  double x = 0;
  auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size() || !std::isfinite(x))
    Fail(tag.line, std::string("a number for '") + name + "' on <" + tag.name + ">, got '" + *v + "'");
  return x;
}

bool FcdReader::Next(FcdTimestep* out) {
  if (finished_) return false;
  Tag tag;
  if (!started_) {
    if (!NextTag(&tag)) Fail(line_, "<fcd-export> (an empty file)");
    if (tag.name != "fcd-export" || tag.closing)
      Fail(tag.line, "<fcd-export> as the root element of a SUMO FCD file, got <" + tag.name + ">");
    started_ = true;
    if (tag.self_closing) return !(finished_ = true);
  }
  for (;;) {
    if (!NextTag(&tag)) Fail(line_, "</fcd-export> before the end of the file (truncated file)");
    if (tag.closing && tag.name == "fcd-export") return !(finished_ = true);
    if (tag.name != "timestep" || tag.closing) Fail(tag.line, "<timestep>, got <" + std::string(tag.closing ? "/" : "") + tag.name + ">");
    out->time_s = Number(tag, "time", true);
    out->line = tag.line;
    if (out->time_s < last_time_) Fail(tag.line, "timesteps in increasing time");
    last_time_ = out->time_s;
    out->vehicles.clear();
    if (tag.self_closing) return true;
    break;
  }
  for (;;) {
    if (!NextTag(&tag)) Fail(line_, "</timestep> before the end of the file (truncated file)");
    if (tag.closing && tag.name == "timestep") return true;
    if (tag.name == "person" || tag.name == "container") {
      if (!tag.self_closing && !tag.closing) SkipUntil(("</" + tag.name + ">").c_str());
      continue;
    }
    if (tag.name != "vehicle" || tag.closing) Fail(tag.line, "<vehicle> inside <timestep>, got <" + tag.name + ">");
    FcdVehicle v;
    const std::string* id = Find(tag, "id");
    if (!id) Fail(tag.line, "attribute 'id' on <vehicle>");
    v.id = *id;
    v.x = Number(tag, "x", true);
    v.y = Number(tag, "y", true);
    v.z = Number(tag, "z", false);
    v.angle_deg = Number(tag, "angle", true);
    v.speed_mps = Number(tag, "speed", true);
    if (const std::string* t = Find(tag, "type")) v.type = *t;
    if (const std::string* l = Find(tag, "lane")) v.lane = *l;
    v.line = tag.line;
    out->vehicles.push_back(std::move(v));
    if (!tag.self_closing) SkipUntil("</vehicle>");
  }
}

}  // namespace egads::demo
