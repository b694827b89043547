// scincus.track, fit_wave, curvature, segment_angles: the tracking module's steps on a video
// source or on MarkerTracks. Settings are the options structs' visit() fields as keywords.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "python/bindings.hpp"
#include "tracking/curvature.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/video_tracking.hpp"
#include "tracking/wave_fit.hpp"

namespace scincus::python {
namespace {

// What `scincus track` finds in a video: the tracks in pixels and in the lab frame, and the
// linking statistics it prints.
struct TrackResult {
  tracking::PixelTracks pixels;
  core::MarkerTracks tracks;
  int width = 0, height = 0, first_frame = 0, identity_breaks = 0, gaps_closed = 0;
  double detected_fraction = 0.0, unlinked_per_frame = 0.0;
  bool snout_known = false;
  core::Termination termination = core::Termination::converged;
  std::string message;
};

// A numpy array frames x height x width as the reader's in-memory source: uint8 and uint16 are
// read in place (a non-contiguous array is made contiguous first); any other real dtype is
// converted to float32, whose values must lie in [0, 1].
tracking::FrameStack frame_stack(const py::array& frames, py::array& keep) {
  if (frames.ndim() != 3) {
    throw core::InputError("frames", "shape", std::to_string(frames.ndim()) + " dimensions",
                           "frames x height x width");
  }
  const auto kind = frames.dtype().kind();
  tracking::FrameStack stack;
  if (frames.dtype().is(py::dtype::of<std::uint8_t>())) {
    keep = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(frames);
    stack.depth = CV_8U;
  } else if (frames.dtype().is(py::dtype::of<std::uint16_t>())) {
    keep = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(frames);
    stack.depth = CV_16U;
  } else if (kind == 'f' || kind == 'i' || kind == 'u') {
    keep = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(frames);
    stack.depth = CV_32F;
  } else {
    throw py::type_error("track(): frames of dtype " + py::str(frames.dtype()).cast<std::string>() +
                         ": expected uint8, uint16 or floats in [0, 1]");
  }
  stack.data = keep.data();
  stack.frames = long(keep.shape(0));
  stack.height = long(keep.shape(1));
  stack.width = long(keep.shape(2));
  return stack;
}

TrackResult track(const py::object& source, double fps, double px_per_mm,
                  const py::object& seeds_px, const py::kwargs& kwargs) {
  const bool in_memory = py::isinstance<py::array>(source);
  if (!in_memory && !py::isinstance<py::str>(source) &&
      !py::isinstance(source, py::module_::import("pathlib").attr("PurePath"))) {
    throw py::type_error(
        "track(): the source is a path (a video file, a folder of images or a printf pattern) "
        "or a numpy array of frames (frames x height x width)");
  }
  // The command line's checks, with its messages.
  if (!(fps > 0)) throw core::InputError("", "--fps", core::format_value(fps), "positive");
  if (!(px_per_mm > 0)) {
    throw core::InputError("", "--px-per-mm", core::format_value(px_per_mm), "positive");
  }
  auto options = options_from_kwargs<tracking::VideoTrackingOptions>(kwargs, "track");
  if (!seeds_px.is_none()) {
    const core::RowMatrix seeds = to_matrix(seeds_px, "seeds_px");
    if (seeds.cols() != 2) {
      throw core::InputError("", "seeds_px", std::to_string(seeds.cols()) + " columns",
                             "markers x 2 (x_px, y_px)");
    }
    for (Eigen::Index j = 0; j < seeds.rows(); ++j)
      options.seeds_px.emplace_back(seeds(j, 0), seeds(j, 1));
  }
  py::array pixels;  // holds the frames (or their contiguous copy) while the GIL is released
  std::unique_ptr<tracking::VideoReader> reader;
  if (in_memory) {
    reader = std::make_unique<tracking::VideoReader>(frame_stack(source.cast<py::array>(), pixels));
  } else {
    reader = std::make_unique<tracking::VideoReader>(
        std::filesystem::path(py::str(source).cast<std::string>()));
  }
  py::gil_scoped_release release;
  auto video = tracking::track_video(*reader, options);
  TrackResult result;
  result.tracks = tracking::to_lab_frame(video.tracks, fps, px_per_mm * 1e3);
  result.pixels = std::move(video.tracks);
  result.width = video.width;
  result.height = video.height;
  result.first_frame = video.first_frame;
  result.identity_breaks = video.identity_breaks;
  result.gaps_closed = video.gaps_closed;
  result.detected_fraction = video.detected_fraction;
  result.termination = video.termination;
  result.message = video.message;
  result.unlinked_per_frame = video.unlinked_per_frame;
  result.snout_known = video.snout_known;
  return result;
}

tracking::WaveFit fit_wave(const core::MarkerTracks& tracks, bool check, const std::string& source,
                           const py::kwargs& kwargs) {
  const auto options = options_from_kwargs<tracking::WaveFitOptions>(kwargs, "fit_wave");
  py::gil_scoped_release release;
  tracking::WaveFit fit = tracking::fit_wave(tracks, options, source);
  // As `scincus wave` refuses it: a fit that did not converge is an error with its message.
  if (check && !fit.ok()) {
    throw core::SolveError(source, "wave fit", std::string(to_string(fit.termination)),
                           fit.message);
  }
  return fit;
}

core::Field curvature(const core::MarkerTracks& tracks, const py::kwargs& kwargs) {
  const auto options = options_from_kwargs<tracking::CurvatureOptions>(kwargs, "curvature");
  py::gil_scoped_release release;
  return tracking::body_curvature(tracks, options);
}

}  // namespace

void register_tracking(py::module_& m) {
  py::class_<tracking::PixelTracks> pixels(
      m, "PixelTracks",
      "Marker positions in image pixels (top-left pixel centre at 0, 0; y down).");
  pixels.def_readonly("method", &tracking::PixelTracks::method)
      .def_property_readonly("x_px",
                             [](py::object self) {
                               return matrix_view(self.cast<const tracking::PixelTracks&>().x_px,
                                                  self);
                             })
      .def_property_readonly("y_px",
                             [](py::object self) {
                               return matrix_view(self.cast<const tracking::PixelTracks&>().y_px,
                                                  self);
                             })
      .def_property_readonly("quality", [](py::object self) {
        return matrix_view(self.cast<const tracking::PixelTracks&>().quality, self);
      });

  py::class_<TrackResult>(m, "TrackResult", "Markers found and linked in a video.")
      .def_readonly("tracks", &TrackResult::tracks,
                    "lab frame, m (x_px / px_per_m, -y_px / px_per_m)")
      .def_readonly("pixels", &TrackResult::pixels)
      .def_readonly("width", &TrackResult::width)
      .def_readonly("height", &TrackResult::height)
      .def_readonly("first_frame", &TrackResult::first_frame)
      .def_readonly("detected_fraction", &TrackResult::detected_fraction)
      .def_property_readonly(
          "termination",
          [](const TrackResult& r) { return std::string(core::to_string(r.termination)); },
          "converged (every requested marker in every frame) or poor_fit (some missing)")
      .def_readonly("message", &TrackResult::message)
      .def_readonly("identity_breaks", &TrackResult::identity_breaks)
      .def_readonly("gaps_closed", &TrackResult::gaps_closed)
      .def_readonly("unlinked_per_frame", &TrackResult::unlinked_per_frame)
      .def_readonly("snout_known", &TrackResult::snout_known)
      .def("__repr__", [](const TrackResult& r) {
        return "TrackResult(frames=" + std::to_string(r.tracks.frames()) +
               ", markers=" + std::to_string(r.tracks.markers()) + ", detected_fraction=" +
               py::repr(py::float_(r.detected_fraction)).cast<std::string>() + ")";
      });

  py::class_<tracking::WaveFit> fit(m, "WaveFit", "The travelling-wave fit and how it went.");
  fit.def_property_readonly(
         "termination",
         [](const tracking::WaveFit& f) { return std::string(to_string(f.termination)); })
      .def_readonly("message", &tracking::WaveFit::message)
      .def_readonly("wave", &tracking::WaveFit::wave)
      .def_readonly("phase_rad", &tracking::WaveFit::phase_rad)
      .def_readonly("heading_rad", &tracking::WaveFit::heading_rad)
      .def_property_readonly("r2_per_frame",
                             [](py::object self) {
                               return vector_view(
                                   self.cast<const tracking::WaveFit&>().r2_per_frame, self);
                             })
      .def_property_readonly("times_s",
                             [](py::object self) {
                               return vector_view(self.cast<const tracking::WaveFit&>().times_s,
                                                  self);
                             })
      .def_readonly("residual_rms_m", &tracking::WaveFit::residual_rms_m)
      .def_readonly("noise_sigma_m", &tracking::WaveFit::noise_sigma_m)
      .def_readonly("observations", &tracking::WaveFit::observations)
      .def_readonly("iterations", &tracking::WaveFit::iterations)
      .def_readonly("standard_errors_ok", &tracking::WaveFit::standard_errors_ok)
      .def_readonly("initial_f_hz", &tracking::WaveFit::initial_f_hz)
      .def_readonly("initial_lambda_m", &tracking::WaveFit::initial_lambda_m)
      .def_readonly("initial_amplitude_m", &tracking::WaveFit::initial_amplitude_m)
      .def_readonly("guess_s", &tracking::WaveFit::guess_s)
      .def_readonly("solve_s", &tracking::WaveFit::solve_s)
      .def_readonly("covariance_s", &tracking::WaveFit::covariance_s)
      .def_property_readonly("ok", &tracking::WaveFit::ok)
      .def("__repr__", [](const tracking::WaveFit& f) {
        return "WaveFit(termination='" + std::string(to_string(f.termination)) +
               "', message=" + py::repr(py::str(f.message)).cast<std::string>() + ")";
      });

  const std::string track_doc =
      "track(source, fps, px_per_mm, seeds_px=None, **settings)\n\nMarkers of an x-ray video "
      "(a video file, a folder of images, a printf pattern, or a numpy array frames x height x "
      "width: uint8 and uint16 read in place, other real dtypes as float32 in [0, 1]), found, "
      "localized and linked: the `scincus track` step. seeds_px: markers x 2 first-frame positions "
      "(their order is "
      "kept).\n\nSettings ([tracking] TOML keys, defaults):\n" +
      settings_doc<tracking::VideoTrackingOptions>();
  m.def("track", &track, py::arg("source"), py::arg("fps"), py::arg("px_per_mm"),
        py::arg("seeds_px") = py::none(), track_doc.c_str());

  const std::string fit_doc =
      "fit_wave(tracks, check=True, source='', **settings)\n\nThe travelling wave y = A "
      "sin(2 pi/lambda (x + v_w t)) fitted to lab-frame MarkerTracks: the `scincus wave` fit. "
      "check: raise ValueError, as the command line does, when the fit did not converge "
      "(False returns it with its termination and message). source names the input in "
      "messages.\n\nSettings ([wave_fit] TOML keys, defaults):\n" +
      settings_doc<tracking::WaveFitOptions>();
  m.def("fit_wave", &fit_wave, py::arg("tracks"), py::arg("check") = true, py::arg("source") = "",
        fit_doc.c_str());

  const std::string curvature_doc =
      "curvature(tracks, **settings)\n\nCurvature kappa(s, t) of the midline through the markers, "
      "1/m, kappa > 0 where the body is concave on the animal's left. The default representation "
      "'auto' is the estimator of `scincus wave` and `analyze` (pass heading_rad=fit.heading_rad "
      "for their numbers to the bit).\n\n"
      "Settings ([curvature] TOML keys, defaults):\n" +
      settings_doc<tracking::CurvatureOptions>();
  m.def("curvature", &curvature, py::arg("tracks"), curvature_doc.c_str());
  m.def(
      "segment_angles",
      [](const core::MarkerTracks& tracks) {
        py::gil_scoped_release release;
        return tracking::segment_angles(tracks);
      },
      py::arg("tracks"),
      "Turning angle at each interior marker (rad, times x (markers - 2)), same sign as "
      "curvature.");
  m.def(
      "tracking_settings",
      [] {
        py::dict d;
        d["track"] = settings_dict(tracking::VideoTrackingOptions{});
        d["fit_wave"] = settings_dict(tracking::WaveFitOptions{});
        d["curvature"] = settings_dict(tracking::CurvatureOptions{});
        return d;
      },
      "The settings of track, fit_wave and curvature, with their defaults.");
}

}  // namespace scincus::python
