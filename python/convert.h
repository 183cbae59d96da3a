// Conversions between Python values and the C++ libraries' inputs, shared by
// the three submodules. Every failure throws std::invalid_argument naming the
// Python parameter, which pybind11 raises as ValueError, like the libraries'
// own validation messages.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace m3po::python {

namespace py = pybind11;

// The array type every numeric input is converted to: float64, C order.
using ForcedArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// str(value) for a theorem / form / convention given as a str or an int (3 is "3").
std::string Text(const py::handle& value);

// value, which must be integral and in [1, INT_MAX]; else "name must be an
// integer >= 1, got value" (the libraries' message for k and k_max).
int PositiveInteger(const char* name, double value);

// os.fspath(path) as a string.
std::string PathText(const py::handle& path);

// value as an array of min_ndim..max_ndim axes; else "name must be <what>,
// got shape ..." (or "... a number or an array of numbers" if not numeric).
ForcedArray NumericArray(const py::handle& value, const char* name, int min_ndim, int max_ndim, const char* what);

// A 1-D array_like as a vector of doubles; a scalar is one entry.
Eigen::VectorXd Vector(const py::handle& value, const char* name);
// A 2-D array_like (rows x dims) as a matrix; a 1-D one is a column (dims = 1).
Eigen::MatrixXd Matrix(const py::handle& value, const char* name);
// A 3-D array_like (members x rows x dims) as one matrix per member.
std::vector<Eigen::MatrixXd> Matrices(const py::handle& value, const char* name);

// C++ results as new numpy arrays: (size), (rows x cols) in C order.
py::array_t<double> ToArray(const std::vector<double>& values);
py::array_t<double> ToArray(const Eigen::VectorXd& values);
py::array_t<double> ToArray(const Eigen::MatrixXd& values);

// Numeric arguments broadcast against each other by numpy's rules, for the
// vectorised bounds functions: every point of the broadcast shape is one C++
// call with one value of each argument.
class Broadcast {
 public:
  // Adds an argument (a number or an array_like of numbers); returns its index
  // into the values ForEach passes. Throws naming it if it is not numeric or
  // does not broadcast with those added before.
  int Add(const char* name, const py::handle& value);

  // True when every argument was 0-d: the result is a Python number.
  bool scalar() const { return shape_.empty(); }
  const std::vector<py::ssize_t>& shape() const { return shape_; }
  py::ssize_t size() const;

  // Calls f(values, point) for point = 0..size()-1 in C order, values[i] being
  // argument i at that point. An std::invalid_argument from f is re-thrown with
  // the point's index appended, so an array with one bad entry says which.
  // Reads array memory only, so it may run with the GIL released.
  template <class F>
  void ForEach(F&& f) const;

 private:
  std::string IndexText(py::ssize_t point) const;
  std::vector<const char*> names_;
  std::vector<ForcedArray> arrays_;
  std::vector<py::ssize_t> shape_;
};

// One output of a vectorised call: a Python number when every input was a
// scalar, else a numpy array of the broadcast shape (T = double or long).
template <class T>
class Output {
 public:
  explicit Output(const Broadcast& grid)
      : scalar_(grid.scalar()), array_(grid.shape()), data_(array_.mutable_data()) {}
  T& operator[](py::ssize_t point) { return data_[point]; }
  py::object Result() const { return scalar_ ? py::cast(data_[0]) : py::object(array_); }

 private:
  bool scalar_;
  py::array_t<T> array_;
  T* data_;
};

template <class F>
void Broadcast::ForEach(F&& f) const {
  const size_t n = arrays_.size(), nd = shape_.size();
  // Byte strides of each argument along each output axis; 0 where it is broadcast.
  std::vector<std::vector<py::ssize_t>> strides(n, std::vector<py::ssize_t>(nd, 0));
  std::vector<const char*> at(n);
  for (size_t a = 0; a < n; ++a) {
    const ForcedArray& arr = arrays_[a];
    const size_t offset = nd - static_cast<size_t>(arr.ndim());
    for (size_t d = offset; d < nd; ++d) {
      if (arr.shape(d - offset) != 1) strides[a][d] = arr.strides(d - offset);
    }
    at[a] = reinterpret_cast<const char*>(arr.data());
  }
  std::vector<py::ssize_t> index(nd, 0);
  std::vector<double> values(n);
  const py::ssize_t total = size();
  for (py::ssize_t point = 0; point < total; ++point) {
    for (size_t a = 0; a < n; ++a) values[a] = *reinterpret_cast<const double*>(at[a]);
    try {
      f(values.data(), point);
    } catch (const std::invalid_argument& e) {
      if (scalar()) throw;
      throw std::invalid_argument(std::string(e.what()) + " (at index " + IndexText(point) + ")");
    }
    for (size_t d = nd; d-- > 0;) {  // Odometer: the last axis moves fastest.
      for (size_t a = 0; a < n; ++a) at[a] += strides[a][d];
      if (++index[d] < shape_[d]) break;
      for (size_t a = 0; a < n; ++a) at[a] -= strides[a][d] * shape_[d];
      index[d] = 0;
    }
  }
}

}  // namespace m3po::python
