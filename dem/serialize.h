#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cairn::dem
{
  /**
   * @brief Appends plain values to a byte buffer (checkpoints).
   *
   * Values are copied byte by byte (native endianness and layout): a checkpoint is read back by
   * the same build on the same machine type. Only plain data (no pointers, no std::string
   * members) may be put with put(); strings and vectors have their own overloads.
   */
  class ByteWriter
  {
  public:
    template <typename T>
    void
    put(const T &value)
    {
      static_assert(std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>,
                    "only plain data can be written byte by byte");
      const std::size_t n = bytes_.size();
      bytes_.resize(n + sizeof(T));
      std::memcpy(bytes_.data() + n, static_cast<const void *>(&value), sizeof(T));
    }
    template <typename T>
    void
    put(const std::vector<T> &values)
    {
      put(static_cast<std::uint64_t>(values.size()));
      const std::size_t n = bytes_.size();
      bytes_.resize(n + values.size() * sizeof(T));
      if (!values.empty())
        std::memcpy(bytes_.data() + n,
                    static_cast<const void *>(values.data()),
                    values.size() * sizeof(T));
    }
    void
    put(const std::string &s)
    {
      put(static_cast<std::uint64_t>(s.size()));
      bytes_.insert(bytes_.end(), s.begin(), s.end());
    }
    void
    put_bytes(const std::vector<char> &b)
    {
      put(static_cast<std::uint64_t>(b.size()));
      bytes_.insert(bytes_.end(), b.begin(), b.end());
    }

    std::vector<char> &
    bytes()
    {
      return bytes_;
    }
    const std::vector<char> &
    bytes() const
    {
      return bytes_;
    }

  private:
    std::vector<char> bytes_;
  };

  /// Reads what ByteWriter wrote; throws std::runtime_error("checkpoint: truncated ...") past
  /// the end instead of reading garbage.
  class ByteReader
  {
  public:
    ByteReader(const char *data, std::size_t size)
      : p_(data)
      , end_(data + size)
    {}
    explicit ByteReader(const std::vector<char> &b)
      : ByteReader(b.data(), b.size())
    {}

    template <typename T>
    T
    get()
    {
      T value;
      need(sizeof(T));
      std::memcpy(static_cast<void *>(&value), p_, sizeof(T));
      p_ += sizeof(T);
      return value;
    }
    template <typename T>
    void
    get(T &value)
    {
      value = get<T>();
    }
    template <typename T>
    void
    get(std::vector<T> &values)
    {
      const auto n = get<std::uint64_t>();
      if (n > static_cast<std::uint64_t>(end_ - p_) / (sizeof(T) > 0 ? sizeof(T) : 1))
        throw std::runtime_error("checkpoint: truncated or corrupt data (a list of " +
                                 std::to_string(n) + " entries)");
      values.resize(n);
      if (n > 0)
        std::memcpy(static_cast<void *>(values.data()), p_, n * sizeof(T));
      p_ += n * sizeof(T);
    }
    void
    get(std::string &s)
    {
      const auto n = get<std::uint64_t>();
      need(n);
      s.assign(p_, n);
      p_ += n;
    }
    std::vector<char>
    get_bytes()
    {
      const auto n = get<std::uint64_t>();
      need(n);
      std::vector<char> b(p_, p_ + n);
      p_ += n;
      return b;
    }
    bool
    at_end() const
    {
      return p_ == end_;
    }

  private:
    void
    need(std::uint64_t n) const
    {
      if (n > static_cast<std::uint64_t>(end_ - p_))
        throw std::runtime_error("checkpoint: truncated or corrupt data");
    }
    const char *p_, *end_;
  };

  /// FNV-1a 64-bit hash: the checksum at the end of a checkpoint file.
  inline std::uint64_t
  fnv1a(const char *data, std::size_t n)
  {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i < n; ++i)
      {
        h ^= static_cast<unsigned char>(data[i]);
        h *= 0x100000001b3ULL;
      }
    return h;
  }
} // namespace cairn::dem
