// Template members of YamlReader (included by yaml_reader.h).
#ifndef NF_CORE_YAML_READER_IMPL_H_
#define NF_CORE_YAML_READER_IMPL_H_

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "nf/core/check.h"

namespace nf {
namespace yaml_internal {
template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
template <typename T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}
}  // namespace yaml_internal

template <typename T>
T YamlReader::Convert(const YAML::Node& value, const std::string& key) const {
  if constexpr (yaml_internal::IsVector<T>::value) {
    using E = typename T::value_type;
    if (!value.IsSequence()) Throw(value, key, std::string("expected a list of ") + yaml_internal::TypeName<E>());
    T out;
    for (size_t i = 0; i < value.size(); ++i) out.push_back(Convert<E>(value[i], key + "[" + std::to_string(i) + "]"));
    return out;
  } else {
    if (!value.IsScalar()) Throw(value, key, std::string("expected ") + yaml_internal::TypeName<T>());
    try {
      if constexpr (std::is_same_v<T, std::string>) {
        return value.Scalar();
      } else if constexpr (std::is_floating_point_v<T>) {
        const std::string& text = value.Scalar();
        double v = value.as<double>();
        if (!(v == v) || v == 1.0 / 0.0 || v == -1.0 / 0.0) {
          Throw(value, key, "expected a finite number");
        }
        (void)text;
        return static_cast<T>(v);
      } else {
        return value.as<T>();
      }
    } catch (const YAML::BadConversion&) {
      Throw(value, key, std::string("expected ") + yaml_internal::TypeName<T>());
    }
  }
}

template <typename T>
void YamlReader::Read(const std::string& key, T* value) {
  state_->known.insert(key);
  YAML::Node v = Lookup(key);
  if (!v) return;
  if (v.IsNull()) Throw(v, key, std::string("expected ") + yaml_internal::TypeName<T>() + ", got nothing");
  *value = Convert<T>(v, KeyPath(key));
}

template <typename T>
void YamlReader::Require(const std::string& key, T* value) {
  state_->known.insert(key);
  if (!Lookup(key)) Throw(node_, KeyPath(key), "is required but missing");
  Read(key, value);
}

}  // namespace nf

#endif  // NF_CORE_YAML_READER_IMPL_H_
