#include "common/config/text_config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace qs {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (first_.empty()) first_ = "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " + message;
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

[[noreturn]] void BadValue(std::string_view key, std::string_view value, std::string_view expected) {
  throw ConfigError("--set " + std::string(key) + "=" + std::string(value) + ": expected " + std::string(expected));
}

template <typename T>
T ParseInteger(std::string_view key, std::string_view text) {
  const std::string s(text);
  errno = 0;
  char* end = nullptr;
  long long v = 0;
  unsigned long long u = 0;
  if constexpr (std::is_signed_v<T>) v = std::strtoll(s.c_str(), &end, 10);
  else u = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || (!std::is_signed_v<T> && s[0] == '-'))
    BadValue(key, text, std::is_signed_v<T> ? "an integer" : "a non-negative integer");
  if constexpr (std::is_signed_v<T>) {
    if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) BadValue(key, text, "an integer in range");
    return static_cast<T>(v);
  } else {
    if (u > std::numeric_limits<T>::max()) BadValue(key, text, "an integer in range");
    return static_cast<T>(u);
  }
}

double ParseReal(std::string_view key, std::string_view text) {
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) BadValue(key, text, "a finite number");
  return v;
}

void SetScalar(std::string_view key, std::string_view value, const FieldDescriptor* field, Message* msg) {
  const Reflection* r = msg->GetReflection();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32: r->SetInt32(msg, field, ParseInteger<int32_t>(key, value)); break;
    case FieldDescriptor::CPPTYPE_INT64: r->SetInt64(msg, field, ParseInteger<int64_t>(key, value)); break;
    case FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(msg, field, ParseInteger<uint32_t>(key, value)); break;
    case FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(msg, field, ParseInteger<uint64_t>(key, value)); break;
    case FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(msg, field, static_cast<float>(ParseReal(key, value))); break;
    case FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(msg, field, ParseReal(key, value)); break;
    case FieldDescriptor::CPPTYPE_BOOL:
      if (value == "true" || value == "1") r->SetBool(msg, field, true);
      else if (value == "false" || value == "0") r->SetBool(msg, field, false);
      else BadValue(key, value, "true or false");
      break;
    case FieldDescriptor::CPPTYPE_STRING: r->SetString(msg, field, std::string(value)); break;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const auto* ev = field->enum_type()->FindValueByName(std::string(value));
      if (ev == nullptr) BadValue(key, value, "one of the values of enum " + field->enum_type()->full_name());
      r->SetEnum(msg, field, ev);
      break;
    }
    case FieldDescriptor::CPPTYPE_MESSAGE: BadValue(key, value, "a field of message " + field->message_type()->full_name() + ", not the message");
  }
}

}  // namespace

void ParseTextConfig(const std::string& text, const std::string& source, Message* msg) {
  google::protobuf::TextFormat::Parser parser;
  FirstErrorCollector errors;
  parser.RecordErrorsTo(&errors);
  msg->Clear();
  if (!parser.ParseFromString(text, msg)) {
    throw ConfigError(source + ": " + (errors.first().empty() ? std::string("does not parse") : errors.first()));
  }
}

void LoadConfigFile(const std::string& path, Message* msg) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read config file " + path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("error reading config file " + path);
  ParseTextConfig(text, path, msg);
}

void ApplyOverride(std::string_view assignment, Message* msg) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set " + std::string(assignment) + ": expected key.path=value");
  }
  const std::string_view key = assignment.substr(0, eq);
  const std::string_view value = assignment.substr(eq + 1);
  Message* current = msg;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    const std::string name(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    const FieldDescriptor* field = current->GetDescriptor()->FindFieldByName(name);
    if (field == nullptr) {
      throw ConfigError("--set " + std::string(key) + ": unknown key (" + current->GetDescriptor()->full_name() +
                        " has no field '" + name + "')");
    }
    if (field->is_repeated()) throw ConfigError("--set " + std::string(key) + ": repeated fields cannot be set");
    if (dot == std::string_view::npos) {
      SetScalar(key, value, field, current);
      return;
    }
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
      throw ConfigError("--set " + std::string(key) + ": unknown key ('" + name + "' is not a message)");
    }
    current = current->GetReflection()->MutableMessage(current, field);
    start = dot + 1;
  }
}

void ApplyOverrides(const std::vector<std::string>& assignments, Message* msg) {
  for (const auto& a : assignments) ApplyOverride(a, msg);
}

std::string ToTextConfig(const Message& msg) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(msg, &out);
  return out;
}

}  // namespace qs
