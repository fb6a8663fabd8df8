#include "endure/io/render.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file.hpp"

namespace endure {

namespace {

using Draw = std::function<void(cairo_t*)>;

struct CairoDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, CairoDeleter>;

constexpr std::uint32_t kBackground = 0xffffff;
constexpr std::uint32_t kArenaFill = 0xf3f1ea;
constexpr std::uint32_t kArenaBorder = 0x555555;
constexpr std::uint32_t kObstacle = 0x8a8f98;
constexpr std::uint32_t kEdge = 0x64b5f6;
constexpr std::uint32_t kTreasure = 0xe0a800;
constexpr std::uint32_t kBin = 0x2e7d32;
constexpr std::uint32_t kStation = 0x1565c0;
constexpr std::uint32_t kInk = 0x212121;
constexpr double kHeaderPx = 28.0;
constexpr double kMarginPx = 12.0;

void set_rgb(cairo_t* cr, std::uint32_t rgb, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((rgb >> 16) & 0xffU) / 255.0, ((rgb >> 8) & 0xffU) / 255.0,
                        (rgb & 0xffU) / 255.0, alpha);
}

void show_text(cairo_t* cr, double x, double y, double size_px, const std::string& text,
               bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Draws into a PNG or SVG surface chosen by the extension of `path`, then writes it atomically.
void draw_to_file(const std::string& path, int width_px, int height_px, const Draw& draw) {
  const std::string ext = lower_extension(path);
  std::string bytes;
  if (ext == ".png") {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get());
    cairo_surface_flush(surface.get());
    if (cairo_surface_write_to_png_stream(surface.get(), append_to_string, &bytes) !=
        CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": cairo could not encode the PNG");
  } else if (ext == ".svg") {
    SurfacePtr surface(
        cairo_svg_surface_create_for_stream(append_to_string, &bytes, width_px, height_px));
    {
      ContextPtr cr(cairo_create(surface.get()));
      draw(cr.get());
    }
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": cairo could not encode the SVG");
  } else {
    throw InputError(path, "", "unsupported picture format '" + ext + "': use .png or .svg");
  }
  write_file_atomically(path, bytes);
}

// Arena metres to picture pixels: uniform scale, arena centred below the header line.
struct Mapping {
  double scale = 1.0;
  double ox = 0.0;
  double oy = 0.0;
  double x_min_m = 0.0;
  double y_max_m = 0.0;
  double x(double x_m) const { return ox + (x_m - x_min_m) * scale; }
  double y(double y_m) const { return oy + (y_max_m - y_m) * scale; }
};

Mapping make_mapping(const RecordingMeta& meta, const RenderOptions& o) {
  const double header = o.text ? kHeaderPx : 0.0;
  const double aw = meta.x_max_m - meta.x_min_m;
  const double ah = meta.y_max_m - meta.y_min_m;
  const double avail_w = o.width_px - 2.0 * kMarginPx;
  const double avail_h = o.height_px - header - 2.0 * kMarginPx;
  Mapping m;
  m.scale = std::max(1e-6, std::min(avail_w / aw, avail_h / ah));
  m.ox = (o.width_px - aw * m.scale) / 2.0;
  m.oy = header + kMarginPx + (avail_h - ah * m.scale) / 2.0;
  m.x_min_m = meta.x_min_m;
  m.y_max_m = meta.y_max_m;
  return m;
}

void draw_arena(cairo_t* cr, const RecordingMeta& meta, const Mapping& m) {
  cairo_rectangle(cr, m.x(meta.x_min_m), m.y(meta.y_max_m), (meta.x_max_m - meta.x_min_m) * m.scale,
                  (meta.y_max_m - meta.y_min_m) * m.scale);
  set_rgb(cr, kArenaFill);
  cairo_fill_preserve(cr);
  set_rgb(cr, kArenaBorder);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  set_rgb(cr, kObstacle);
  for (const auto& [c, r] : meta.disc_obstacles) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, m.x(c.x), m.y(c.y), r * m.scale, 0.0, 2.0 * kPi);
    cairo_fill(cr);
  }
  for (const auto& poly : meta.polygon_obstacles) {
    for (const Vec2& v : poly) cairo_line_to(cr, m.x(v.x), m.y(v.y));
    cairo_close_path(cr);
    cairo_fill(cr);
  }
}

void draw_edges(cairo_t* cr, const RecordingFrame& f, const Mapping& m) {
  set_rgb(cr, kEdge, 0.6);
  cairo_set_line_width(cr, 1.2);
  for (const auto& [a, b] : f.edges) {
    const Pose& p = f.pose[static_cast<std::size_t>(a)];
    const Pose& q = f.pose[static_cast<std::size_t>(b)];
    cairo_move_to(cr, m.x(p.x), m.y(p.y));
    cairo_line_to(cr, m.x(q.x), m.y(q.y));
  }
  cairo_stroke(cr);
}

void draw_trails(cairo_t* cr, const Recording& rec, std::size_t frame, double trail_s,
                 const Mapping& m) {
  const double frame_s = rec.meta.dt_s * static_cast<double>(rec.meta.record_every);
  const auto back = static_cast<std::size_t>(std::max(0.0, trail_s / std::max(1e-9, frame_s)));
  const std::size_t first = frame > back ? frame - back : 0;
  cairo_set_line_width(cr, 2.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t i = 0; i < rec.meta.robot_count(); ++i) {
    for (std::size_t k = first; k <= frame; ++k) {
      const Pose& p = rec.frames[k].pose[i];
      cairo_line_to(cr, m.x(p.x), m.y(p.y));
    }
    set_rgb(cr, state_color_rgb(rec.frames[frame].state[i]), 0.35);
    cairo_stroke(cr);
  }
}

void draw_diamond(cairo_t* cr, double x, double y, double half) {
  cairo_move_to(cr, x, y - half);
  cairo_line_to(cr, x + half, y);
  cairo_line_to(cr, x, y + half);
  cairo_line_to(cr, x - half, y);
  cairo_close_path(cr);
}

void draw_sites(cairo_t* cr, const RecordingMeta& meta, const RecordingFrame& f, const Mapping& m,
                bool text) {
  const double site_px = std::max(5.0, 0.06 * m.scale);
  for (std::size_t j = 0; j < meta.treasure_m.size(); ++j) {
    const double x = m.x(meta.treasure_m[j].x);
    const double y = m.y(meta.treasure_m[j].y);
    draw_diamond(cr, x, y, site_px);
    set_rgb(cr, kTreasure, f.treasure_available[j] != 0 ? 1.0 : 0.2);
    cairo_fill_preserve(cr);
    set_rgb(cr, 0x8d6e00);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    if (text) {
      set_rgb(cr, kInk);
      show_text(cr, x + site_px + 2.0, y + 4.0, 11.0, fmt::format("{:g}", meta.treasure_value[j]));
    }
  }
  for (const Vec2& b : meta.bin_m) {
    cairo_rectangle(cr, m.x(b.x) - site_px, m.y(b.y) - site_px, 2.0 * site_px, 2.0 * site_px);
    set_rgb(cr, kBin);
    cairo_fill(cr);
  }
  for (std::size_t s = 0; s < meta.station_m.size(); ++s) {
    const double x = m.x(meta.station_m[s].x);
    const double y = m.y(meta.station_m[s].y);
    const double half = site_px * 1.3;
    cairo_rectangle(cr, x - half, y - half, 2.0 * half, 2.0 * half);
    set_rgb(cr, kStation, 0.25);
    cairo_fill_preserve(cr);
    set_rgb(cr, kStation);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    const RecordedStation& st = f.stations[s];
    // The occupant is tied to its pad; queued robots show as dots beside the station.
    if (st.occupant >= 0) {
      const Pose& p = f.pose[static_cast<std::size_t>(st.occupant)];
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, m.x(p.x), m.y(p.y));
      cairo_set_line_width(cr, st.occupant_charging ? 3.0 : 1.0);
      cairo_stroke(cr);
    }
    for (std::size_t q = 0; q < st.queue.size(); ++q) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x + half + 6.0 + 8.0 * static_cast<double>(q), y - half, 3.0, 0.0, 2.0 * kPi);
      set_rgb(cr, state_color_rgb(RobotState::kWaitForCharger));
      cairo_fill_preserve(cr);
      set_rgb(cr, kInk);
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
    }
  }
}

void draw_claims(cairo_t* cr, const RecordingMeta& meta, const RecordingFrame& f,
                 const Mapping& m) {
  const double dashes[] = {4.0, 4.0};
  cairo_set_dash(cr, dashes, 2, 0.0);
  cairo_set_line_width(cr, 1.0);
  for (std::size_t i = 0; i < f.pose.size(); ++i) {
    const std::int32_t t = f.task_target[i];
    if (t < 0 || f.alive[i] == 0) continue;
    Vec2 target;
    if (f.task_kind[i] == Task::Kind::kTreasure && f.carrying[i] < 0 &&
        static_cast<std::size_t>(t) < meta.treasure_m.size())
      target = meta.treasure_m[static_cast<std::size_t>(t)];
    else if (f.task_kind[i] == Task::Kind::kCharge &&
             static_cast<std::size_t>(t) < meta.station_m.size())
      target = meta.station_m[static_cast<std::size_t>(t)];
    else
      continue;
    cairo_move_to(cr, m.x(f.pose[i].x), m.y(f.pose[i].y));
    cairo_line_to(cr, m.x(target.x), m.y(target.y));
    set_rgb(cr, state_color_rgb(f.state[i]), 0.6);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

std::uint32_t battery_color(double fraction, double min_fraction) {
  if (fraction <= min_fraction) return 0xe53935;
  return fraction < 0.5 ? 0xfb8c00 : 0x43a047;
}

void draw_robots(cairo_t* cr, const RecordingMeta& meta, const RecordingFrame& f, const Mapping& m,
                 bool text) {
  const double r = std::max(4.0, kRobotDrawRadiusM * m.scale);
  for (std::size_t i = 0; i < f.pose.size(); ++i) {
    const double x = m.x(f.pose[i].x);
    const double y = m.y(f.pose[i].y);
    const bool alive = f.alive[i] != 0;
    const RobotState state = alive ? f.state[i] : RobotState::kDead;
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, r, 0.0, 2.0 * kPi);
    set_rgb(cr, state_color_rgb(state));
    cairo_fill_preserve(cr);
    set_rgb(cr, kInk);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    // Heading: a bar from halfway out to the rim, so the centre keeps the state colour.
    const double c = std::cos(f.pose[i].theta);
    const double s = -std::sin(f.pose[i].theta);  // pixel y points down
    cairo_move_to(cr, x + 0.45 * r * c, y + 0.45 * r * s);
    cairo_line_to(cr, x + r * c, y + r * s);
    cairo_set_line_width(cr, std::max(2.0, 0.25 * r));
    cairo_stroke(cr);
    if (f.carrying[i] >= 0) {
      draw_diamond(cr, x, y, 0.4 * r);
      set_rgb(cr, kTreasure);
      cairo_fill(cr);
    }
    // Battery bar above the robot.
    const double cap = meta.battery_capacity_pct[i] > 0.0 ? meta.battery_capacity_pct[i] : 100.0;
    const double fraction = std::clamp(f.energy_pct[i] / cap, 0.0, 1.0);
    const double bw = std::max(16.0, 2.0 * r);
    const double bx = x - bw / 2.0;
    const double by = y - r - 8.0;
    cairo_rectangle(cr, bx, by, bw, 4.0);
    set_rgb(cr, 0x424242);
    cairo_fill(cr);
    cairo_rectangle(cr, bx, by, bw * fraction, 4.0);
    set_rgb(cr, battery_color(fraction, meta.min_energy_pct / cap));
    cairo_fill(cr);
    if (text) {
      set_rgb(cr, kInk);
      show_text(cr, x + r + 1.0, y + r + 8.0, 10.0, std::to_string(i));
    }
  }
}

void draw_header(cairo_t* cr, const Recording& rec, const RecordingFrame& f) {
  const RecordingMeta& meta = rec.meta;
  set_rgb(cr, kInk);
  show_text(
      cr, kMarginPx, 19.0, 14.0,
      fmt::format("{} | {} | seed {} | iteration {} | t = {:.1f} s | delivered {} (value {:g}) "
                  "| dead {}",
                  meta.scenario_name, meta.policy, meta.seed, f.iteration,
                  static_cast<double>(f.iteration) * meta.dt_s, f.treasures_delivered,
                  f.treasure_value_delivered, f.deaths),
      true);
}

void draw_frame(cairo_t* cr, const Recording& rec, std::size_t frame, const RenderOptions& o) {
  if (frame >= rec.frames.size()) throw std::out_of_range("render: frame index past the recording");
  const RecordingFrame& f = rec.frames[frame];
  const Mapping m = make_mapping(rec.meta, o);
  set_rgb(cr, kBackground);
  cairo_paint(cr);
  draw_arena(cr, rec.meta, m);
  if (o.comm_edges) draw_edges(cr, f, m);
  if (o.trail_s > 0.0) draw_trails(cr, rec, frame, o.trail_s, m);
  draw_sites(cr, rec.meta, f, m, o.text);
  draw_claims(cr, rec.meta, f, m);
  draw_robots(cr, rec.meta, f, m, o.text);
  if (o.text) draw_header(cr, rec, f);
}

}  // namespace

std::uint32_t state_color_rgb(RobotState state) {
  static constexpr std::array<std::uint32_t, kRobotStateCount> kColors{
      0x9e9e9e,  // idle
      0x1e88e5,  // go_to_treasure
      0x43a047,  // go_to_bin
      0xfb8c00,  // go_to_charger
      0xfdd835,  // wait_for_charger
      0x8e24aa,  // charging
      0xe53935,  // escaping_deadlock
      0x00acc1,  // reconnecting
      0x424242,  // dead
  };
  return kColors[static_cast<std::size_t>(state)];
}

Vec2 arena_to_pixel(const RecordingMeta& meta, const RenderOptions& options, Vec2 p_m) {
  const Mapping m = make_mapping(meta, options);
  return {m.x(p_m.x), m.y(p_m.y)};
}

Image render_frame_image(const Recording& recording, std::size_t frame,
                         const RenderOptions& options) {
  SurfacePtr surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, options.width_px, options.height_px));
  {
    ContextPtr cr(cairo_create(surface.get()));
    draw_frame(cr.get(), recording, frame, options);
  }
  cairo_surface_flush(surface.get());
  Image image;
  image.width_px = options.width_px;
  image.height_px = options.height_px;
  image.argb.resize(static_cast<std::size_t>(options.width_px) *
                    static_cast<std::size_t>(options.height_px));
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const auto stride = static_cast<std::size_t>(cairo_image_surface_get_stride(surface.get()));
  const auto row_bytes = static_cast<std::size_t>(options.width_px) * 4;
  for (std::size_t y = 0; y < static_cast<std::size_t>(options.height_px); ++y)
    std::memcpy(image.argb.data() + y * static_cast<std::size_t>(options.width_px),
                data + y * stride, row_bytes);
  return image;
}

void render_frame_file(const Recording& recording, std::size_t frame, const std::string& path,
                       const RenderOptions& options) {
  draw_to_file(path, options.width_px, options.height_px,
               [&](cairo_t* cr) { draw_frame(cr, recording, frame, options); });
}

}  // namespace endure
