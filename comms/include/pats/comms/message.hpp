#pragma once
/// \file
/// \brief Ownership of generated C messages and helpers to fill their strings and sequences.
///
/// A generated struct owns its strings and sequence buffers through `dds_alloc`; `Message<T>`
/// frees them with `dds_sample_free(DDS_FREE_CONTENTS)` when it goes out of scope. Use the
/// helpers below to assign fields: they allocate with `dds_alloc`, set `_release`, and free
/// what the field held before, so a `Message<T>` never leaks or double-frees.

#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "pats/comms/messages.hpp"

namespace pats::comms {

/// \brief Owns one generated message of type T (zero-initialised), freeing its contents on
/// destruction. Move-only; not thread-safe (like any value).
template <DdsMessage T>
class Message {
 public:
  Message() noexcept { std::memset(static_cast<void*>(&value_), 0, sizeof(T)); }
  ~Message() { release(); }
  Message(Message&& other) noexcept : Message() { swap(other); }
  Message& operator=(Message&& other) noexcept {
    if (this != &other) {
      release();
      swap(other);
    }
    return *this;
  }
  Message(const Message&) = delete;
  Message& operator=(const Message&) = delete;

  T& get() noexcept { return value_; }
  const T& get() const noexcept { return value_; }
  T* operator->() noexcept { return &value_; }
  const T* operator->() const noexcept { return &value_; }
  T& operator*() noexcept { return value_; }
  const T& operator*() const noexcept { return value_; }

  void swap(Message& other) noexcept {
    alignas(T) unsigned char tmp[sizeof(T)];
    std::memcpy(tmp, static_cast<void*>(&value_), sizeof(T));
    std::memcpy(static_cast<void*>(&value_), static_cast<void*>(&other.value_), sizeof(T));
    std::memcpy(static_cast<void*>(&other.value_), tmp, sizeof(T));
  }

 private:
  void release() noexcept {
    dds_sample_free(&value_, MessageTraits<T>::descriptor(), DDS_FREE_CONTENTS);
    std::memset(static_cast<void*>(&value_), 0, sizeof(T));
  }
  T value_;
};

/// \brief Replaces a string field's contents (allocated with dds_alloc, freed by Message).
inline void assignString(char*& field, std::string_view text) {
  char* copy = dds_string_alloc(text.size());
  if (copy == nullptr) throw std::bad_alloc();
  std::memcpy(copy, text.data(), text.size());
  copy[text.size()] = '\0';
  dds_string_free(field);
  field = copy;
}

/// \brief The text of a string field; an unset (null) string reads as empty.
inline std::string_view viewString(const char* field) noexcept {
  return field == nullptr ? std::string_view{} : std::string_view{field};
}

/// \brief A generated `dds_sequence_*` struct.
template <class Seq>
concept DdsSequence = requires(Seq s) {
  s._maximum;
  s._length;
  s._buffer;
  s._release;
};

template <DdsSequence Seq>
using SequenceElement = std::remove_pointer_t<decltype(Seq::_buffer)>;

/// \brief Makes `seq` hold `count` zeroed elements of trivially copyable type (numbers, or
/// structs without strings/sequences). Whatever it held before is freed.
template <DdsSequence Seq>
  requires std::is_trivially_copyable_v<SequenceElement<Seq>>
void resizeSequence(Seq& seq, std::size_t count) {
  using E = SequenceElement<Seq>;
  if (count > UINT32_MAX) throw std::length_error("DDS sequence longer than 2^32-1 elements");
  E* buffer = nullptr;
  if (count > 0) {
    buffer = static_cast<E*>(dds_alloc(count * sizeof(E)));
    if (buffer == nullptr) throw std::bad_alloc();
    std::memset(static_cast<void*>(buffer), 0, count * sizeof(E));
  }
  if (seq._release) dds_free(seq._buffer);
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(count);
  seq._maximum = static_cast<std::uint32_t>(count);
  seq._release = true;
}

/// \brief Copies `values` into a sequence of numbers (or trivially copyable structs).
template <DdsSequence Seq>
  requires std::is_trivially_copyable_v<SequenceElement<Seq>>
void assignSequence(Seq& seq, std::span<const SequenceElement<Seq>> values) {
  resizeSequence(seq, values.size());
  if (!values.empty()) std::memcpy(seq._buffer, values.data(), values.size_bytes());
}

/// \brief The elements of a sequence, as a span (valid while the message lives).
template <DdsSequence Seq>
std::span<const SequenceElement<Seq>> viewSequence(const Seq& seq) noexcept {
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}

/// \brief Replaces a `sequence<string>` with copies of `texts`.
inline void assignStrings(dds_sequence_string& seq, std::span<const std::string> texts) {
  if (texts.size() > UINT32_MAX) throw std::length_error("DDS sequence longer than 2^32-1");
  char** buffer = nullptr;
  if (!texts.empty()) {
    buffer = static_cast<char**>(dds_alloc(texts.size() * sizeof(char*)));
    if (buffer == nullptr) throw std::bad_alloc();
    std::memset(static_cast<void*>(buffer), 0, texts.size() * sizeof(char*));
    for (std::size_t i = 0; i < texts.size(); ++i) assignString(buffer[i], texts[i]);
  }
  for (std::uint32_t i = 0; i < seq._length && seq._buffer != nullptr; ++i) {
    dds_string_free(seq._buffer[i]);
  }
  if (seq._release) dds_free(seq._buffer);
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(texts.size());
  seq._maximum = seq._length;
  seq._release = true;
}

/// \brief Copies of the strings of a `sequence<string>`.
inline std::vector<std::string> viewStrings(const dds_sequence_string& seq) {
  std::vector<std::string> out;
  out.reserve(seq._length);
  for (std::uint32_t i = 0; i < seq._length && seq._buffer != nullptr; ++i) {
    out.emplace_back(viewString(seq._buffer[i]));
  }
  return out;
}

/// \brief Makes a fresh (empty) sequence of structs hold `count` zeroed elements, to be filled
/// with the helpers above; throws std::logic_error if it is not empty.
template <DdsSequence Seq>
void allocateStructSequence(Seq& seq, std::size_t count) {
  using E = SequenceElement<Seq>;
  if (seq._buffer != nullptr || seq._length != 0) {
    throw std::logic_error("allocateStructSequence: sequence is not empty");
  }
  if (count > UINT32_MAX) throw std::length_error("DDS sequence longer than 2^32-1 elements");
  if (count == 0) return;
  auto* buffer = static_cast<E*>(dds_alloc(count * sizeof(E)));
  if (buffer == nullptr) throw std::bad_alloc();
  std::memset(static_cast<void*>(buffer), 0, count * sizeof(E));
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(count);
  seq._maximum = static_cast<std::uint32_t>(count);
  seq._release = true;
}

}  // namespace pats::comms
