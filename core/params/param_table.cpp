#include "core/params/param_table.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/util/error.h"

namespace opensf {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
// clang 14 has no aggregate deduction (C++20 P1816) yet: the guide says it.
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

ParamType typeOf(ParamRef ref) {
  switch (ref.index()) {
    case 0: return ParamType::Float;
    case 1: return ParamType::Int;
    case 2: return ParamType::Bool;
    case 3: return ParamType::Enum;
    default: return ParamType::Size;
  }
}

std::string trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return {};
  const auto end = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(begin, end - begin + 1));
}

bool parseDouble(const std::string& text, double& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

bool parseInt(const std::string& text, int& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

std::string choiceList(const std::vector<std::string>& choices) {
  std::string out;
  for (const auto& c : choices) out += (out.empty() ? "" : ", ") + c;
  return out;
}

std::string rangeText(const ParamSpec& spec) {
  std::ostringstream os;
  os << spec.min << " to " << spec.max;
  if (!spec.unit.empty()) os << ' ' << spec.unit;
  return os.str();
}

}  // namespace

std::string_view paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Float: return "float";
    case ParamType::Int: return "int";
    case ParamType::Bool: return "bool";
    case ParamType::Enum: return "enum";
    case ParamType::Size: return "size";
  }
  return "?";
}

void ParamTable::add(ParamSpec spec, ParamRef ref) {
  spec.type = typeOf(ref);
  const auto dot = spec.key.rfind('.');
  spec.group = dot == std::string::npos ? std::string() : spec.key.substr(0, dot);
  if (find(spec.key)) throw Error("parameter registered twice: " + spec.key);
  entries_.push_back({std::move(spec), ref});
}

const ParamEntry* ParamTable::find(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.spec.key == key) return &e;
  return nullptr;
}

const ParamEntry& ParamTable::at(std::string_view key) const {
  if (const auto* e = find(key)) return *e;
  throw Error("unknown parameter '" + std::string(key) + "' (opensf params lists them)");
}

ParamValue readRef(ParamRef ref) {
  return std::visit([](auto* p) -> ParamValue { return *p; }, ref);
}

ParamValue ParamTable::get(std::string_view key) const { return readRef(at(key).ref); }

void checkParamValue(const ParamSpec& spec, const ParamValue& value) {
  const auto fail = [&](const std::string& why) {
    throw Error("parameter " + spec.key + ": " + why);
  };
  const auto expectType = [&](std::size_t index) {
    static constexpr const char* kNames[] = {"a number", "a whole number", "true or false",
                                             "a name", "a size WxH"};
    if (value.index() != index)
      fail(std::string("expected ") + kNames[index] + ", got " + formatParamValue(value));
  };
  switch (spec.type) {
    case ParamType::Float: {
      expectType(0);
      const double v = std::get<double>(value);
      if (!std::isfinite(v)) fail("expected a finite number");
      if (v < spec.min || v > spec.max)
        fail(formatParamValue(value) + " is out of range (" + rangeText(spec) + ")");
      break;
    }
    case ParamType::Int: {
      expectType(1);
      const int v = std::get<int>(value);
      if (v < spec.min || v > spec.max)
        fail(formatParamValue(value) + " is out of range (" + rangeText(spec) + ")");
      if (!spec.choices.empty()) {
        bool allowed = false;
        for (const auto& c : spec.choices) allowed |= c == std::to_string(v);
        if (!allowed) fail(std::to_string(v) + " is not allowed (one of: " + choiceList(spec.choices) + ")");
      }
      break;
    }
    case ParamType::Bool: expectType(2); break;
    case ParamType::Enum: {
      expectType(3);
      const auto& v = std::get<std::string>(value);
      bool known = false;
      for (const auto& c : spec.choices) known |= c == v;
      if (!known) fail("'" + v + "' is not one of: " + choiceList(spec.choices));
      break;
    }
    case ParamType::Size: {
      expectType(4);
      const auto s = std::get<Size2>(value);
      if (s.width < spec.min || s.width > spec.max || s.height < spec.min || s.height > spec.max)
        fail(formatParamValue(value) + " is out of range (each side " + rangeText(spec) + ")");
      break;
    }
  }
}

void ParamTable::set(std::string_view key, const ParamValue& value) {
  const auto& entry = at(key);
  // An int is a fine value for a float parameter ("threshold": 1 in JSON).
  ParamValue v = value;
  if (entry.spec.type == ParamType::Float && std::holds_alternative<int>(v))
    v = static_cast<double>(std::get<int>(v));
  checkParamValue(entry.spec, v);
  std::visit(
      [&](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        *field = std::get<T>(v);
      },
      entry.ref);
}

ParamValue parseParamValue(const ParamSpec& spec, std::string_view raw) {
  const std::string text = trim(raw);
  const auto fail = [&](const char* expected) -> ParamValue {
    throw Error("parameter " + spec.key + ": '" + text + "' is not " + expected);
  };
  switch (spec.type) {
    case ParamType::Float: {
      double v = 0;
      if (!parseDouble(text, v)) return fail("a number");
      return v;
    }
    case ParamType::Int: {
      int v = 0;
      if (!parseInt(text, v)) return fail("a whole number");
      return v;
    }
    case ParamType::Bool:
      if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "off" || text == "no") return false;
      return fail("true or false");
    case ParamType::Enum: return text;
    case ParamType::Size: {
      const auto x = text.find_first_of("xX");
      Size2 s;
      if (x == std::string::npos || !parseInt(text.substr(0, x), s.width) ||
          !parseInt(text.substr(x + 1), s.height))
        return fail("a size WxH (e.g. 160x120)");
      return s;
    }
  }
  return fail("valid");
}

void ParamTable::setFromText(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw Error("'" + std::string(assignment) + "' is not key=value");
  const std::string key = trim(assignment.substr(0, eq));
  const auto& entry = at(key);
  set(key, parseParamValue(entry.spec, assignment.substr(eq + 1)));
}

std::string formatParamValue(const ParamValue& value) {
  return std::visit(Overloaded{
                        [](double v) {
                          std::ostringstream os;
                          os << v;
                          return os.str();
                        },
                        [](int v) { return std::to_string(v); },
                        [](bool v) { return std::string(v ? "true" : "false"); },
                        [](const std::string& v) { return v; },
                        [](const Size2& v) {
                          return std::to_string(v.width) + "x" + std::to_string(v.height);
                        },
                    },
                    value);
}

}  // namespace opensf
