// A Python class of read-only fields over a C++ result struct, whose repr
// lists the fields by name: Summary(n=500, mean=0.12, ...).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

namespace m3po::python {

namespace py = pybind11;

template <class T>
class Record {
 public:
  Record(py::handle scope, const char* name, const char* doc) : name_(name), class_(scope, name, doc) {}

  // A struct member, e.g. Field("mean", &Summary::mean, "...").
  template <class D>
  Record& Field(const char* name, D T::*member, const char* doc) {
    class_.def_readonly(name, member, doc);
    shown_.push_back(name);
    return *this;
  }
  // A computed field; `shown` = false leaves it out of the repr (long arrays).
  template <class Getter>
  Record& Property(const char* name, Getter&& getter, const char* doc, bool shown = true) {
    class_.def_property_readonly(name, std::forward<Getter>(getter), doc);
    if (shown) shown_.push_back(name);
    return *this;
  }
  // Defines __repr__ from the fields so far; returns the class for methods.
  py::class_<T>& Done() {
    class_.def("__repr__", [name = name_, shown = shown_](const py::object& self) {
      std::string s = name + "(";
      for (size_t i = 0; i < shown.size(); ++i) {
        s += (i ? ", " : "") + shown[i] + "=" + std::string(py::repr(self.attr(shown[i].c_str())));
      }
      return s + ")";
    });
    return class_;
  }

 private:
  std::string name_;
  py::class_<T> class_;
  std::vector<std::string> shown_;
};

}  // namespace m3po::python
