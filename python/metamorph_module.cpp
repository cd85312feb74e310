// The Python module `metamorph`: the public C++ API (metamorph/mesh_io.h, metamorph/morph.h)
// with meshes as numpy arrays, vertices float64 (n, 3) and faces int64 (m, 3). Errors are
// Python exceptions carrying the message the CLI prints (metamorph.InputError, UsageError,
// InternalError, all metamorph.Error); the GIL is released while the library works.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>

#include "metamorph/mesh_io.h"
#include "metamorph/morph.h"
#include "pipeline/morph_report.h"

namespace py = pybind11;
using namespace metamorph;

namespace {

using Vertices = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Indices = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// A (rows, 3) array, or a UsageError naming `what`.
template <typename Array>
Array rows_of_three(const py::handle& object, const char* what) {
  Array a = Array::ensure(object);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw UsageError(std::string(what) + " must be an array of shape (n, 3)");
  return a;
}

TriangleMesh to_mesh(const py::handle& vertices, const py::handle& faces) {
  const Vertices v = rows_of_three<Vertices>(vertices, "vertices");
  const Indices f = rows_of_three<Indices>(faces, "faces");
  TriangleMesh mesh;
  auto vv = v.unchecked<2>();
  for (py::ssize_t i = 0; i < vv.shape(0); ++i)
    mesh.positions.emplace_back(vv(i, 0), vv(i, 1), vv(i, 2));
  auto ff = f.unchecked<2>();
  for (py::ssize_t i = 0; i < ff.shape(0); ++i) {
    Face face{};
    for (int k = 0; k < 3; ++k) {
      if (ff(i, k) < 0 || ff(i, k) >= static_cast<std::int64_t>(mesh.positions.size()))
        throw UsageError("faces: face " + std::to_string(i) + " refers to vertex " +
                         std::to_string(ff(i, k)) + ", which does not exist");
      face[k] = static_cast<int>(ff(i, k));
    }
    mesh.faces.push_back(face);
  }
  return mesh;
}

/// A (V, F) pair: a tuple or list of two arrays.
TriangleMesh to_mesh(const py::object& pair, const char* what) {
  const py::sequence s = py::reinterpret_borrow<py::sequence>(pair);
  if (!py::isinstance<py::sequence>(pair) || py::len(s) != 2)
    throw UsageError(std::string(what) + " must be a (vertices, faces) pair of arrays");
  return to_mesh(s[0], s[1]);
}

py::tuple from_mesh(const TriangleMesh& mesh) {
  Vertices v({static_cast<py::ssize_t>(mesh.positions.size()), py::ssize_t{3}});
  auto vv = v.mutable_unchecked<2>();
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) vv(i, k) = mesh.positions[i][k];
  Indices f({static_cast<py::ssize_t>(mesh.faces.size()), py::ssize_t{3}});
  auto ff = f.mutable_unchecked<2>();
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) ff(i, k) = mesh.faces[i][k];
  return py::make_tuple(v, f);
}

std::vector<VertexPair> to_pairs(const py::object& pairs, const char* what) {
  std::vector<VertexPair> out;
  if (pairs.is_none()) return out;
  const Indices p = Indices::ensure(pairs);
  if (!p || p.ndim() != 2 || p.shape(1) != 2)
    throw UsageError(std::string(what) + " must be an int array of shape (k, 2)");
  auto pp = p.unchecked<2>();
  for (py::ssize_t i = 0; i < pp.shape(0); ++i)
    out.push_back({static_cast<int>(pp(i, 0)), static_cast<int>(pp(i, 1))});
  return out;
}

Interpolation interpolation_from(const std::string& name) {
  if (name == "auto") return Interpolation::automatic;
  if (name == "linear") return Interpolation::linear;
  if (name == "normalized") return Interpolation::normalized;
  if (name == "rigid") return Interpolation::rigid;
  if (name == "arap") return Interpolation::arap;
  throw UsageError("interpolation: '" + name + "' is not auto, linear, normalized, rigid or arap");
}

Morph morph_meshes(const py::object& source, const py::object& target, const py::object& pairs,
                   const py::object& features, const std::string& pcf,
                   const std::string& interpolation, bool second_pass, bool geomorph,
                   double geomorph_window, int threads) {
  const TriangleMesh s = to_mesh(source, "source"), t = to_mesh(target, "target");
  const MorphOptions options{.pairs = to_pairs(pairs, "pairs"),
                             .features = to_pairs(features, "features"),
                             .priority_preset = pcf,
                             .interpolation = interpolation_from(interpolation),
                             .second_pass = second_pass,
                             .geomorph = geomorph,
                             .geomorph_window = geomorph_window,
                             .threads = threads};
  const py::gil_scoped_release release;
  return prepare_morph(s, t, options);
}

}  // namespace

PYBIND11_MODULE(metamorph, m) {
  m.doc() =
      "metamorph: morph one triangle mesh into another of different connectivity (Lin & Lee, "
      "TVCG 2005). Meshes are (vertices, faces) numpy arrays: float64 (n, 3), int64 (m, 3).";
  static py::exception<Error> error(m, "Error");
  static py::exception<InputError> input_error(m, "InputError", error.ptr());
  static py::exception<UsageError> usage_error(m, "UsageError", error.ptr());
  static py::exception<InternalError> internal_error(m, "InternalError", error.ptr());
  // The most derived first: the first translator that matches wins.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(usage_error.ptr(), e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(internal_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::class_<Morph>(m, "Morph", "A prepared (or loaded) morph: frame(t) for any t in [0, 1].")
      .def(
          "frame",
          [](const Morph& morph, double t) {
            TriangleMesh mesh;
            {
              const py::gil_scoped_release release;
              mesh = morph.frame(t);
            }
            return from_mesh(mesh);
          },
          py::arg("t"),
          "The mesh at time t as (vertices, faces): frame(0) is the source, frame(1) the "
          "target, byte for byte what `metamorph morph` writes for t.")
      .def_property_readonly(
          "stats",
          [](const Morph& morph) {
            return py::module_::import("json").attr("loads")(
                morph_stats_json(morph.stats()).dump());
          },
          "What was decided and counted, with the keys of stats.json.")
      .def_property_readonly(
          "source_to_target",
          [](const Morph& morph) {
            const std::vector<int>& map = morph.source_to_target();
            Indices out(static_cast<py::ssize_t>(map.size()));
            auto o = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < map.size(); ++i) o(i) = map[i];
            return out;
          },
          "Per source vertex: the target vertex it was matched with, or -1.")
      .def(
          "save",
          [](const Morph& morph, const std::filesystem::path& file) {
            const py::gil_scoped_release release;
            morph.save(file);
          },
          py::arg("path"), "Writes the .morph file that `metamorph extract` reads.");

  m.def(
      "read_mesh",
      [](const std::filesystem::path& file) {
        TriangleMesh mesh;
        {
          const py::gil_scoped_release release;
          mesh = read_mesh(file);
        }
        return from_mesh(mesh);
      },
      py::arg("path"), "Reads an OBJ, OFF, PLY or STL file as (vertices, faces).");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& file, const py::object& vertices, const py::object& faces) {
        const TriangleMesh mesh = to_mesh(vertices, faces);
        const py::gil_scoped_release release;
        write_mesh(file, mesh);
      },
      py::arg("path"), py::arg("vertices"), py::arg("faces"),
      "Writes an OBJ, OFF or PLY file (the extension says which; exact coordinates).");
  const char* morph_doc =
      "Morphs source into target, both (vertices, faces). pairs: int (k, 2) corresponding "
      "vertices (disks: >= 3 boundary corners; closed: >= 4 layout corners or 1-3 seeds); "
      "features: closed meshes, pairs met inside the patches; pcf: linear, ease, split, "
      "subdivide; interpolation: auto, linear, normalized, rigid, arap.";
  for (const char* name : {"morph", "prepare_morph"})
    m.def(name, &morph_meshes, py::arg("source"), py::arg("target"), py::arg("pairs") = py::none(),
          py::arg("features") = py::none(), py::arg("pcf") = "ease",
          py::arg("interpolation") = "auto", py::arg("second_pass") = true,
          py::arg("geomorph") = true, py::arg("geomorph_window") = 0.1, py::arg("threads") = 0,
          morph_doc);
  m.def(
      "load_morph",
      [](const std::filesystem::path& file) {
        const py::gil_scoped_release release;
        return read_morph(file);
      },
      py::arg("path"), "Reads a .morph file written by Morph.save or `metamorph morph`.");
}
