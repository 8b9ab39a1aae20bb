#pragma once
// A parser callback for nlohmann::json::parse that finds a key given twice in one object (nlohmann keeps
// the last one silently) and names the JSON path of the value being read. Used by the scene and the
// scenario parsers.
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scene_file_json.hpp"

namespace needlesteer::io {

// Duplicate keys: nlohmann keeps the last one silently, so the parser callback tracks the keys of
// every open object and remembers the JSON path of the first repetition.
class DuplicateKeyCheck {
  using json = nlohmann::json;

 public:
  bool operator()(int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        countElement();
        stack_.push_back({event == json::parse_event_t::object_start, {}, {}, -1});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!stack_.empty()) stack_.pop_back();
        break;
      case json::parse_event_t::key: {
        if (stack_.empty()) break;
        const std::string key = parsed.get<std::string>();
        stack_.back().key = key;
        if (!stack_.back().keys.insert(key).second && !duplicate) duplicate = path(stack_.size());
        break;
      }
      case json::parse_event_t::value:
        countElement();
        break;
    }
    return true;
  }
  std::optional<std::string> duplicate;
  // The path of the value being read: where a number overflowed.
  std::string currentPath() const {
    if (stack_.empty()) return "";
    return path(stack_.size() - 1) + selector(stack_.back(), stack_.back().index + 1);
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    long index;
  };
  static std::string selector(const Frame& f, long index) {
    std::string s(1, '/');
    s += f.object ? scene_json::pointerToken(f.key) : std::to_string(index);
    return s;
  }
  void countElement() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }
  std::string path(size_t frames) const {
    std::string p;
    for (size_t i = 0; i < frames; ++i) p += selector(stack_[i], stack_[i].index);
    return p;
  }
  std::vector<Frame> stack_;
};

}  // namespace needlesteer::io
