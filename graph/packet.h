#pragma once
// A Packet is one immutable value travelling along a port: shared, read-only, type-checked. The
// one exception is take(): a consumer holding the only reference may move the value out instead of
// copying it (a 30 MB candidate table, say).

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
    // Made non-const, so that take() may move from it; every holder sees it as const.
    Packet p = share<T>(std::make_shared<T>(std::move(value)));
    p.movable_ = true;
    return p;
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
  // The value; moved out when this packet holds the only reference to a value made by make(),
  // copied otherwise (another holder may still read it). Leaves this packet empty.
  template <class T>
  T take() {
    check<T>();
    std::shared_ptr<const void> value = std::move(value_);
    if (movable_ && value.use_count() == 1) return std::move(*const_cast<T*>(static_cast<const T*>(value.get())));
    return *static_cast<const T*>(value.get());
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
  bool movable_ = false;  // made by make(): not an object someone else created const
};

}  // namespace utx::graph
