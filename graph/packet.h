#pragma once
// A Packet is one immutable value travelling along a port: shared, read-only, type-checked.

#include <memory>
#include <stdexcept>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <utility>

namespace utx::graph {

// Every type that crosses a port has a user-facing name, used by validation ("port type
// mismatch"), `utexgen inspect` and the docs. Declare it next to the type:
//   UTX_PORT_TYPE(utx::scene::TileInput, "TileInput");
template <class T>
struct PortTypeName;  // specialised by UTX_PORT_TYPE only

#define UTX_PORT_TYPE(Type, Name)                               \
  template <>                                                   \
  struct utx::graph::PortTypeName<Type> {                       \
    static constexpr const char* value = Name;                  \
  }

class PacketTypeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet make(T value) {
    return share<T>(std::make_shared<const T>(std::move(value)));
  }
  template <class T>
  static Packet share(std::shared_ptr<const T> value) {
    Packet p;
    p.type_ = std::type_index(typeid(T));
    p.type_name_ = PortTypeName<T>::value;
    p.value_ = std::move(value);
    return p;
  }

  bool empty() const { return value_ == nullptr; }
  const std::string& type_name() const { return type_name_; }

  template <class T>
  std::shared_ptr<const T> ptr() const {
    check<T>();
    return std::static_pointer_cast<const T>(value_);
  }
  template <class T>
  const T& get() const {
    check<T>();
    return *static_cast<const T*>(value_.get());
  }

 private:
  template <class T>
  void check() const {
    if (value_ == nullptr) throw PacketTypeError("empty packet read as " + std::string(PortTypeName<T>::value));
    if (type_ != std::type_index(typeid(T)))
      throw PacketTypeError("packet of type " + type_name_ + " read as " + PortTypeName<T>::value);
  }

  std::type_index type_ = std::type_index(typeid(void));
  std::string type_name_;
  std::shared_ptr<const void> value_;
};

}  // namespace utx::graph
