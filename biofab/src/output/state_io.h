// The binary state of a run for its checkpoints (biofab run --checkpoint-every, --resume):
// values in the machine's own byte order, as written, so that a resumed run continues from
// bit for bit the state it stopped at. A checkpoint is read back on the machine that wrote it.
#pragma once

#include "biofab/output.h"
#include "fabcore/error.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace biofab::detail {

class StateWriter {
public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_arithmetic_v<T>, "put(): a number; structures are written field by field");
    append(&value, sizeof(T));
  }
  void put(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    append(text.data(), text.size());
  }
  template <int Rows, int Columns>
  void put(const Eigen::Matrix<double, Rows, Columns>& value) {
    append(value.data(), sizeof(double) * Rows * Columns);
  }
  template <typename T>
  void put(const std::vector<T>& values) {
    static_assert(std::is_arithmetic_v<T>, "put(): numbers, Eigen matrices or text; structures field by field");
    put(static_cast<std::uint64_t>(values.size()));
    append(values.data(), sizeof(T) * values.size());
  }
  template <int Rows, int Columns>
  void put(const std::vector<Eigen::Matrix<double, Rows, Columns>>& values) {
    put(static_cast<std::uint64_t>(values.size()));
    for (const auto& value : values) put(value);
  }
  const std::string& bytes() const { return bytes_; }

private:
  void append(const void* data, std::size_t size) {
    if (size > 0) bytes_.append(static_cast<const char*>(data), size);  // an empty vector's data() may be null
  }
  std::string bytes_;
};

// Reads what StateWriter wrote; a checkpoint that ends early or holds counts beyond its size
// is refused (fabcore::InputError naming `source`).
class StateReader {
public:
  StateReader(const std::string& bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}

  template <typename T>
  T get() {
    static_assert(std::is_arithmetic_v<T>, "get(): a number");
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <typename T>
  void get(T& value) {
    if constexpr (std::is_arithmetic_v<T>) {
      value = get<T>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      const std::size_t size = count(1);
      value.assign(bytes_.data() + offset_, size);
      offset_ += size;
    } else {
      get_other(value);
    }
  }
  // The number of elements of `element_size` bytes that follows, checked against what is left.
  std::size_t count(std::size_t element_size) {
    const auto size = get<std::uint64_t>();
    if (element_size > 0 && size > (bytes_.size() - offset_) / element_size) fail("a count beyond the file's end");
    return static_cast<std::size_t>(size);
  }
  bool at_end() const { return offset_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw fabcore::InputError(source_ + ": not a checkpoint of this biofab (" + what +
                              "); start the run again without --resume");
  }

private:
  template <int Rows, int Columns>
  void get_other(Eigen::Matrix<double, Rows, Columns>& value) {
    take(value.data(), sizeof(double) * Rows * Columns);
  }
  template <typename T>
  void get_other(std::vector<T>& values) {
    static_assert(std::is_arithmetic_v<T>, "get(): numbers, Eigen matrices or text; structures field by field");
    values.resize(count(sizeof(T)));
    take(values.data(), sizeof(T) * values.size());
  }
  template <int Rows, int Columns>
  void get_other(std::vector<Eigen::Matrix<double, Rows, Columns>>& values) {
    values.resize(count(sizeof(double) * Rows * Columns));
    for (auto& value : values) take(value.data(), sizeof(double) * Rows * Columns);
  }
  void take(void* data, std::size_t size) {
    if (size > bytes_.size() - offset_) fail("it ends early");
    if (size == 0) return;  // an empty vector's data() may be null, which memcpy may not take
    std::memcpy(data, bytes_.data() + offset_, size);
    offset_ += size;
  }

  const std::string& bytes_;
  std::string source_;
  std::size_t offset_ = 0;
};

// The run's records in a checkpoint: one field list per structure serves both directions.
void put_record(StateWriter& out, const MetricsRow& row);
void get_record(StateReader& in, MetricsRow& row);
void put_record(StateWriter& out, const RunIndicators& summary);
void get_record(StateReader& in, RunIndicators& summary);
void put_record(StateWriter& out, const SurfaceSummary& summary);
void get_record(StateReader& in, SurfaceSummary& summary);

}  // namespace biofab::detail
