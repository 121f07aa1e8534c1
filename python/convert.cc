#include "python/convert.h"

#include <cstring>
#include <map>
#include <vector>

#include "models/joints.h"
#include "models/pose_library.h"
#include "util/error.h"

namespace sleight::python {
namespace {

// The Python classes the C++ errors become (created at import). Never
// freed: a static py::object would be released after the interpreter ends.
py::object& ErrorClass(const char* name) {
  static auto* classes = new std::map<std::string, py::object>;
  return (*classes)[name];
}

// A new exception class sleight.NAME deriving from `bases`.
py::object NewException(py::module_& m, const char* name, const py::tuple& bases,
                        const char* doc) {
  const std::string qualified = std::string("sleight.") + name;
  py::object type = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr));
  if (!type) throw py::error_already_set();
  m.attr(name) = type;
  return type;
}

// Raises `type` with `message`, and `value` as its attribute `name` if one is
// given (a FileError's .path, an OptionError's .field).
void Raise(const py::object& type, const std::string& message, const char* name = nullptr,
           const py::object& value = py::none()) {
  py::object exception = type(message);
  if (name) exception.attr(name) = value;
  PyErr_SetObject(type.ptr(), exception.ptr());
}

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string ExpectedImage(int channels) {
  return channels == 1
             ? "a numpy uint8 array of shape (H, W)"
             : "a numpy uint8 array of shape (H, W, " + std::to_string(channels) + ")";
}

}  // namespace

double NumberFromPython(const py::handle& value, const std::string& what) {
  // int, float, a numpy scalar or 0-d array; not a str (nor bytes, which
  // PyNumber_Check refuses too).
  if (py::isinstance<py::str>(value) || !PyNumber_Check(value.ptr()))
    throw py::type_error(what + ": expected a number, got " + Describe(value));
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

// The values of a sequence or 1-D array of exactly `count` numbers.
std::vector<double> NumbersFromPython(const py::handle& value, size_t count,
                                      const std::string& what) {
  if (py::isinstance<py::str>(value) ||
      (!py::isinstance<py::sequence>(value) && !IsArray(value)))
    throw py::type_error(what + ": expected a dict or a sequence of " +
                         std::to_string(count) + " numbers, got " + Describe(value));
  if (IsArray(value) && py::array(py::reinterpret_borrow<py::object>(value)).ndim() != 1)
    throw py::value_error(what + ": expected " + std::to_string(count) +
                          " numbers, got " + Describe(value));
  const py::sequence items = py::reinterpret_borrow<py::sequence>(
      IsArray(value) ? value.attr("tolist")() : value);
  if (items.size() != count)
    throw py::value_error(what + ": expected " + std::to_string(count) +
                          " numbers, got " + std::to_string(items.size()));
  std::vector<double> numbers;
  for (size_t i = 0; i < count; ++i)
    numbers.push_back(NumberFromPython(items[i], what + "[" + std::to_string(i) + "]"));
  return numbers;
}

namespace {

int ParamIndex(const std::string& name) {
  for (int i = 0; i < HandPose::kNumParams; ++i)
    if (name == HandPose::ParamName(i)) return i;
  return -1;
}

}  // namespace

void RegisterExceptions(py::module_& m) {
  const py::object runtime = py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  const py::object os_error = py::reinterpret_borrow<py::object>(PyExc_OSError);
  const py::object value_error = py::reinterpret_borrow<py::object>(PyExc_ValueError);
  py::object& error = ErrorClass("Error");
  error = NewException(m, "Error", py::make_tuple(runtime),
                       "Every error of Sleight's own (a RuntimeError).");
  ErrorClass("FileError") =
      NewException(m, "FileError", py::make_tuple(error, os_error),
                   "A missing, unreadable, malformed or unwritable file; the message "
                   "starts with the path, also in .path.");
  ErrorClass("OptionError") =
      NewException(m, "OptionError", py::make_tuple(error, value_error),
                   "A bad argument value; the message names the argument, also in .field "
                   "(None where it names none).");
  ErrorClass("ResourceError") =
      NewException(m, "ResourceError", py::make_tuple(error),
                   "A resource that failed (an OpenGL context, a thread).");
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const FileError& e) {
      Raise(ErrorClass("FileError"), e.what(), "path", py::str(e.path()));
    } catch (const OptionError& e) {
      // The keyword it names, or None where it names none.
      Raise(ErrorClass("OptionError"), e.what(), "field",
            e.field().empty() ? py::object(py::none()) : py::object(py::str(e.field())));
    } catch (const ResourceError& e) {
      Raise(ErrorClass("ResourceError"), e.what());
    }
  });
}

bool IsArray(const py::handle& value) { return py::isinstance<py::array>(value); }

std::string Describe(const py::handle& value) {
  if (IsArray(value)) {
    const py::array a = py::reinterpret_borrow<py::array>(value);
    return py::str(a.dtype()).cast<std::string>() + " array of shape " + ShapeText(a);
  }
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

py::array ToArray(const Image8& image) {
  std::vector<py::ssize_t> shape{image.height, image.width};
  if (image.channels != 1) shape.push_back(image.channels);
  py::array_t<uint8_t> a(shape);
  std::memcpy(a.mutable_data(), image.pixels.data(), image.pixels.size());
  return a;
}

py::array ToArray(const ImageF& image) {
  std::vector<py::ssize_t> shape{image.height, image.width};
  if (image.channels != 1) shape.push_back(image.channels);
  py::array_t<float> a(shape);
  std::memcpy(a.mutable_data(), image.pixels.data(), image.pixels.size() * sizeof(float));
  return a;
}

Image8 ImageFromArray(const py::handle& value, const std::string& what, int channels) {
  if (!IsArray(value) ||
      !py::reinterpret_borrow<py::array>(value).dtype().is(py::dtype::of<uint8_t>()))
    throw py::type_error(what + ": expected " + ExpectedImage(channels) + ", got " +
                         Describe(value));
  const py::array any = py::reinterpret_borrow<py::array>(value);
  const bool shape_ok =
      channels == 1 ? any.ndim() == 2 : any.ndim() == 3 && any.shape(2) == channels;
  if (!shape_ok || any.size() == 0)
    throw py::value_error(what + ": expected " + ExpectedImage(channels) + ", got " +
                          Describe(value));
  // A C-contiguous view (or copy, for a strided slice) of the same bytes.
  const auto a =
      py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(value);
  Image8 image(int(a.shape(1)), int(a.shape(0)), channels);
  std::memcpy(image.pixels.data(), a.data(), image.pixels.size());
  return image;
}

HandPose PoseFromPython(const py::handle& pose, const std::string& letter,
                        const std::string& what) {
  HandPose result = letter.empty() ? HandPose{} : PoseLibrary::Builtin().Get(letter).pose;
  if (py::isinstance<py::dict>(pose)) {
    std::array<double, HandPose::kNumParams> v = result.ToVector();
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(pose)) {
      if (!py::isinstance<py::str>(key))
        throw py::type_error(what + ": keys must be parameter names, got " +
                             Describe(key));
      const std::string name = key.cast<std::string>();
      const int index = ParamIndex(name);
      if (index < 0)
        throw py::value_error(what + ": no pose parameter named '" + name +
                              "' (sleight.pose_names() lists the 26)");
      v[index] = NumberFromPython(value, what + "['" + name + "']");
    }
    result = HandPose::FromVector(v);
  } else if (!pose.is_none()) {
    const std::vector<double> numbers =
        NumbersFromPython(pose, HandPose::kNumParams, what);
    std::array<double, HandPose::kNumParams> v{};
    std::copy(numbers.begin(), numbers.end(), v.begin());
    result = HandPose::FromVector(v);
  }
  result.Check();
  return result;
}

py::dict PoseToDict(const HandPose& pose) {
  py::dict d;
  const auto v = pose.ToVector();
  for (int i = 0; i < HandPose::kNumParams; ++i) d[HandPose::ParamName(i)] = v[i];
  return d;
}

HandShape ShapeFromPython(const py::handle& shape, const std::string& what) {
  HandShape s;
  if (shape.is_none()) return s;
  if (!py::isinstance<py::dict>(shape))
    throw py::type_error(
        what +
        ": expected a dict of shape fields (scale, palm_width, palm_length, thickness, "
        "finger_length), got " +
        Describe(shape));
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(shape)) {
    const std::string name = py::str(key).cast<std::string>(),
                      field = what + "['" + name + "']";
    if (name == "scale")
      s.scale = NumberFromPython(value, field);
    else if (name == "palm_width")
      s.palm_width = NumberFromPython(value, field);
    else if (name == "palm_length")
      s.palm_length = NumberFromPython(value, field);
    else if (name == "thickness")
      s.thickness = NumberFromPython(value, field);
    else if (name == "finger_length" && py::isinstance<py::dict>(value)) {
      for (const auto& [finger, length] : py::reinterpret_borrow<py::dict>(value)) {
        const std::string fname = py::str(finger).cast<std::string>();
        int f = 0;
        while (f < kNumFingers && fname != FingerName(Finger(f))) ++f;
        if (f == kNumFingers)
          throw py::value_error(field + ": no finger named '" + fname + "'");
        s.finger_length[f] = NumberFromPython(length, field + "['" + fname + "']");
      }
    } else if (name == "finger_length") {
      const std::vector<double> lengths = NumbersFromPython(value, kNumFingers, field);
      std::copy(lengths.begin(), lengths.end(), s.finger_length.begin());
    } else {
      throw py::value_error(
          what + ": no shape field named '" + name +
          "' (scale, palm_width, palm_length, thickness, finger_length)");
    }
  }
  s.Check();
  return s;
}

py::dict ShapeToDict(const HandShape& shape) {
  py::dict fingers;
  for (int f = 0; f < kNumFingers; ++f)
    fingers[FingerName(Finger(f))] = shape.finger_length[f];
  py::dict d;
  d["scale"] = shape.scale;
  d["palm_width"] = shape.palm_width;
  d["palm_length"] = shape.palm_length;
  d["thickness"] = shape.thickness;
  d["finger_length"] = fingers;
  return d;
}

Side SideFromString(const std::string& side, const std::string& what) {
  if (side == "left") return Side::kLeft;
  if (side == "right") return Side::kRight;
  throw OptionError(what + ": expected 'left' or 'right', got '" + side + "'");
}

py::object JsonToPython(const Json& json) {
  static const auto* loads =
      new py::object(py::module_::import("json").attr("loads"));  // never freed, as above
  return (*loads)(json.dump());
}

std::string PathFromPython(const py::handle& value, const std::string& what) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  const py::object fspath = py::module_::import("os").attr("fspath");
  if (py::hasattr(value, "__fspath__")) {
    const py::object path = fspath(value);
    if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  }
  throw py::type_error(what + ": expected a path (str or pathlib.Path), got " +
                       Describe(value));
}

}  // namespace sleight::python
