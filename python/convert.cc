#include "python/convert.h"

#include <climits>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace m3po::python {
namespace {

// A shape or an index as Python prints a tuple: "()", "(3,)", "(2, 5)".
std::string TupleText(const std::vector<py::ssize_t>& items) {
  std::string s = "(";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + std::to_string(items[i]);
  return s + (items.size() == 1 ? ",)" : ")");
}

std::string ShapeText(const py::array& a) { return TupleText({a.shape(), a.shape() + a.ndim()}); }

// value as a C-contiguous float64 array, or an error naming the parameter.
ForcedArray Numeric(const py::handle& value, const char* name) {
  ForcedArray a = ForcedArray::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw std::invalid_argument(std::string(name) + " must be a number or an array of numbers, got " +
                                std::string(py::repr(value)));
  }
  return a;
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

ForcedArray NumericArray(const py::handle& value, const char* name, int min_ndim, int max_ndim, const char* what) {
  ForcedArray a = Numeric(value, name);
  if (a.ndim() < min_ndim || a.ndim() > max_ndim) {
    throw std::invalid_argument(std::string(name) + " must be " + what + ", got shape " + ShapeText(a));
  }
  return a;
}

std::string Text(const py::handle& value) { return py::str(value); }

int PositiveInteger(const char* name, double value) {
  if (!(value >= 1.0) || value != std::floor(value) || value > INT_MAX) {
    std::ostringstream msg;
    msg << name << " must be an integer >= 1, got " << value;
    throw std::invalid_argument(msg.str());
  }
  return static_cast<int>(value);
}

std::string PathText(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

Eigen::VectorXd Vector(const py::handle& value, const char* name) {
  const ForcedArray a = NumericArray(value, name, 0, 1, "a 1-D array");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

Eigen::MatrixXd Matrix(const py::handle& value, const char* name) {
  const ForcedArray a = NumericArray(value, name, 1, 2, "a 2-D array (rows x dims) or a 1-D array (rows)");
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.ndim() == 2 ? a.shape(1) : 1);
}

std::vector<Eigen::MatrixXd> Matrices(const py::handle& value, const char* name) {
  const ForcedArray a = NumericArray(value, name, 3, 3, "a 3-D array (members x rows x dims)");
  std::vector<Eigen::MatrixXd> out;
  for (py::ssize_t e = 0; e < a.shape(0); ++e) out.emplace_back(Eigen::Map<const RowMajor>(a.data(e), a.shape(1), a.shape(2)));
  return out;
}

py::array_t<double> ToArray(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array_t<double> ToArray(const Eigen::VectorXd& values) {
  return py::array_t<double>(values.size(), values.data());
}

py::array_t<double> ToArray(const Eigen::MatrixXd& values) {
  py::array_t<double> out({values.rows(), values.cols()});
  Eigen::Map<RowMajor>(out.mutable_data(), values.rows(), values.cols()) = values;
  return out;
}

int Broadcast::Add(const char* name, const py::handle& value) {
  ForcedArray a = Numeric(value, name);
  // numpy's rule: align the shapes on the right; each axis must match or be 1.
  const size_t nd = std::max(shape_.size(), static_cast<size_t>(a.ndim()));
  std::vector<py::ssize_t> shape(nd, 1);
  for (size_t d = 0; d < nd; ++d) {
    const py::ssize_t mine = d + shape_.size() >= nd ? shape_[d + shape_.size() - nd] : 1;
    const py::ssize_t theirs = d + a.ndim() >= nd ? a.shape(d + a.ndim() - nd) : 1;
    if (mine != theirs && mine != 1 && theirs != 1) {
      std::string others;
      for (size_t i = 0; i < names_.size(); ++i) others += (i ? ", " : "") + std::string(names_[i]);
      throw std::invalid_argument(std::string(name) + " of shape " + ShapeText(a) + " does not broadcast with shape " +
                                  TupleText(shape_) + " of " + others);
    }
    shape[d] = mine == 1 ? theirs : mine;
  }
  shape_ = shape;
  names_.push_back(name);
  arrays_.push_back(std::move(a));
  return static_cast<int>(arrays_.size()) - 1;
}

py::ssize_t Broadcast::size() const {
  py::ssize_t n = 1;
  for (py::ssize_t s : shape_) n *= s;
  return n;
}

std::string Broadcast::IndexText(py::ssize_t point) const {
  std::vector<py::ssize_t> index(shape_.size());
  for (size_t d = shape_.size(); d-- > 0;) {
    index[d] = point % shape_[d];
    point /= shape_[d];
  }
  return TupleText(index);
}

}  // namespace m3po::python
