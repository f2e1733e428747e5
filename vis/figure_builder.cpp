#include "vis/figure_builder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStdString.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
#include <vtkUnsignedCharArray.h>

namespace fs = std::filesystem;

namespace polygran::vis {

// ---------------------------------------------------------------- figure.h

std::array<double, 2> SceneView::to_pixel(double x, double y) const {
  return {x0 + (x - world.xmin) * pixels_per_metre, y0 + (y - world.ymin) * pixels_per_metre};
}

int Figure::width() const { return image ? image->GetDimensions()[0] : 0; }
int Figure::height() const { return image ? image->GetDimensions()[1] : 0; }

std::array<unsigned char, 3> Figure::pixel(int i, int j) const {
  const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer(i, j, 0));
  return {p[0], p[1], p[2]};
}

void save_png(const Figure& figure, const fs::path& png) {
  if (!figure.image) throw std::runtime_error("save_png: empty figure");
  if (png.has_parent_path()) fs::create_directories(png.parent_path());
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(figure.image);
  writer->SetFileName(png.string().c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::exists(png))
    throw std::runtime_error("cannot write " + png.string());
}

int font_pixels(double font_pt, double print_width_cm, int width) {
  const double cm = font_pt / 72.0 * 2.54;
  const double px = print_width_cm > 0 ? cm / print_width_cm * width : font_pt;
  return std::max(10, static_cast<int>(std::lround(px)));
}

namespace detail {

// ------------------------------------------------------------------- text

const std::string& font_file() {
  static const std::string file = [] {
    const char* candidates[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
    for (const char* c : candidates)
      if (fs::exists(c)) return std::string(c);
    return std::string();
  }();
  return file;
}

bool unicode_text() { return !font_file().empty(); }

static std::string bold_font_file() {
  if (font_file().empty()) return {};
  fs::path bold = fs::path(font_file()).parent_path() / "DejaVuSans-Bold.ttf";
  return fs::exists(bold) ? bold.string() : font_file();
}

void style_text(vtkTextProperty* p, int size_px, const Rgb& color, bool bold) {
  if (unicode_text()) {
    p->SetFontFamily(VTK_FONT_FILE);
    p->SetFontFile(bold ? bold_font_file().c_str() : font_file().c_str());
    p->SetBold(0);
  } else {
    p->SetFontFamilyToArial();
    p->SetBold(bold ? 1 : 0);
  }
  p->SetFontSize(std::max(6, size_px));
  p->SetColor(color.r, color.g, color.b);
  p->SetItalic(0);
  p->SetShadow(0);
  p->SetFrame(0);
  p->SetBackgroundOpacity(0);
}

std::vector<TextPiece> typeset(const std::string& s) {
  static const std::string symbol = "k_coh";
  auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  std::vector<TextPiece> pieces;
  std::string plain;
  for (std::size_t i = 0; i < s.size();) {
    const bool starts = s.compare(i, symbol.size(), symbol) == 0 && (i == 0 || !(word_char(s[i - 1]) || s[i - 1] == '.'));
    const std::size_t end = i + symbol.size();
    if (starts && (end == s.size() || !word_char(s[end]))) {
      plain += "k";
      pieces.push_back({plain, false});
      pieces.push_back({"coh", true});
      plain.clear();
      i = end;
    } else {
      plain += s[i++];
    }
  }
  if (!plain.empty() || pieces.empty()) pieces.push_back({plain, false});
  return pieces;
}

int subscript_size(int size_px) { return std::max(6, static_cast<int>(std::lround(0.7 * size_px))); }

// The line box of one string at one size as VTK measures it: {x0, x1, y0, y1}
// with the bottom-left anchor at the origin; false if no text renderer.
static bool line_box(const std::string& s, int size_px, bool bold, int box[4]) {
  vtkNew<vtkTextProperty> p;
  style_text(p, size_px, palette::text, bold);
  vtkTextRenderer* tr = vtkTextRenderer::GetInstance();
  return tr != nullptr && tr->GetBoundingBox(p, vtkStdString(s), box, 72);
}

// The font's descent (px) below the baseline at size_px.
static int text_descent(int size_px, bool bold) {
  vtkNew<vtkTextProperty> p;
  style_text(p, size_px, palette::text, bold);
  vtkTextRenderer::Metrics m;
  vtkTextRenderer* tr = vtkTextRenderer::GetInstance();
  if (tr == nullptr || !tr->GetMetrics(p, vtkStdString("Tgyf"), m, 72) || m.Descent[1] == 0)
    return static_cast<int>(std::lround(0.2 * size_px));
  return -m.Descent[1];
}

// How far (px) the bottom of a subscript's line box lies below the line's.
static int subscript_offset(int size_px, bool bold) {
  const int drop = static_cast<int>(std::lround(0.18 * size_px));
  return drop + text_descent(subscript_size(size_px), bold) - text_descent(size_px, bold);
}

// The advance (px) of one piece of plain text: where the next piece starts.
// Taken as the width of its line box less one: over 492 pairs of strings at
// 8-48 px, two pieces measured so were 1 px off their concatenation 186
// times, against 342 times with the whole width (FreeType rounds each string).
static int advance(const std::string& s, int size_px, bool bold) {
  int box[4] = {0, 0, 0, 0};
  if (!line_box(s, size_px, bold, box)) return static_cast<int>(0.6 * size_px * s.size());
  return box[1] - box[0];
}

LaidOutText lay_out(const std::string& s, int size_px, bool bold) {
  const std::vector<TextPiece> pieces = typeset(s);
  LaidOutText out;
  int box[4] = {0, 0, 0, 0};
  if (!line_box(pieces.front().text, size_px, bold, box)) {
    out.width = static_cast<int>(0.6 * size_px * s.size());
    out.height = size_px;
    out.pieces.push_back({s, size_px, 0, 0});
    return out;
  }
  out.height = box[3] - box[2] + 1;
  if (pieces.size() == 1) {
    out.width = box[1] - box[0] + 1;
    out.pieces.push_back({s, size_px, 0, 0});
    return out;
  }
  const int sub = subscript_size(size_px), drop = subscript_offset(size_px, bold);
  int pen = 0;
  for (const TextPiece& p : pieces) {
    const int size = p.subscript ? sub : size_px;
    out.pieces.push_back({p.text, size, pen, p.subscript ? -drop : 0});
    pen += advance(p.text, size, bold);
  }
  out.width = pen + 1;
  return out;
}

std::array<int, 2> text_extent(const std::string& s, int size_px, bool bold) {
  const LaidOutText t = lay_out(s, size_px, bold);
  return {t.width, t.height};
}

void add_text(vtkRenderer* renderer, const std::string& s, double x, double y, int size_px, const Rgb& color,
              int hjust, int vjust, bool bold, double orientation) {
  auto actor = [&](const std::string& text, int size, double ax, double ay, int h, int v) {
    vtkNew<vtkTextActor> t;
    t->SetInput(text.c_str());
    vtkTextProperty* p = t->GetTextProperty();
    style_text(p, size, color, bold);
    if (h == 1) p->SetJustificationToCentered();
    else if (h == 2) p->SetJustificationToRight();
    else p->SetJustificationToLeft();
    if (v == 1) p->SetVerticalJustificationToCentered();
    else if (v == 2) p->SetVerticalJustificationToTop();
    else p->SetVerticalJustificationToBottom();
    p->SetOrientation(orientation);
    t->SetPosition(ax, ay);
    renderer->AddActor2D(t);
  };
  const LaidOutText line = lay_out(s, size_px, bold);
  if (line.pieces.size() == 1) {
    actor(s, size_px, x, y, hjust, vjust);
    return;
  }
  // Each piece anchored at the bottom left of its own line box, its offset
  // from the line box's corner turned with the text.
  const double left = -0.5 * hjust * line.width;
  const double bottom = vjust == 0 ? 0.0 : vjust == 1 ? -0.5 * line.height : -1.0 * line.height;
  const double turn = orientation * M_PI / 180.0, c = std::cos(turn), sn = std::sin(turn);
  for (const LaidOutText::Piece& p : line.pieces) {
    const double ox = left + p.dx, oy = bottom + p.dy;
    actor(p.text, p.size_px, x + c * ox - sn * oy, y + sn * ox + c * oy, 0, 0);
  }
}

static std::string fixed_significant(double v, int significant) {
  if (v == 0) return "0";
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  const int decimals = std::max(0, significant - 1 - e);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

static std::string superscript(int n) {
  static const char* digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = n < 0 ? "⁻" : "";
  for (char c : std::to_string(std::abs(n))) out += digits[c - '0'];
  return out;
}

std::string format_number(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  if (v == 0) return "0";
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v)) + 1e-12));
  if (e >= -2 && e <= 3) {
    // Plain digits up to 9999: %g with fewer significant digits than the
    // integer part has would switch to "5e+03".
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", std::max(significant, e + 1), v);
    return buf;
  }
  double m = v / std::pow(10.0, e);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, m);
  std::string mant = buf;
  if (std::fabs(std::fabs(m) - 10.0) < 1e-9) {  // rounding gave 10.0
    return format_number(v > 0 ? std::pow(10.0, e + 1) : -std::pow(10.0, e + 1), significant);
  }
  if (!unicode_text()) return mant + "e" + std::to_string(e);
  if (mant == "1") return "10" + superscript(e);
  if (mant == "-1") return "-10" + superscript(e);
  return mant + "·10" + superscript(e);
}

std::vector<std::string> linear_tick_labels(const std::vector<double>& ticks) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  double biggest = 0;
  for (double v : ticks) biggest = std::max(biggest, std::fabs(v));
  const bool scientific = biggest >= 1e5 || (biggest > 0 && biggest < 1e-3);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::vector<std::string> labels;
  for (double v : ticks) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    labels.push_back(scientific ? format_number(v, 3) : std::string(buf));
  }
  return labels;
}

std::string power_of_ten(int e) {
  if (!unicode_text()) return "1e" + std::to_string(e);
  return "10" + superscript(e);
}

std::string format_time(double s) {
  if (!std::isfinite(s)) return "n/a";
  // The clock is a sum of steps, off its decimal grid by rounding
  // (0.79999999999243; 250 steps of 4e-6 s: 0.00099999999999999829), so the
  // time is first rounded to 1e-9 s. Then three decimals, or as many more (up
  // to six) as the time needs: frames 2e-5 s apart must not all read 0.001 s.
  const double t = std::round(s * 1e9) / 1e9;
  if (!(std::fabs(t) >= 1e-3 || t == 0)) return format_number(s) + " s";
  int decimals = 3;
  while (decimals < 6 && std::fabs(t - std::round(t * std::pow(10.0, decimals)) / std::pow(10.0, decimals)) > 1e-12)
    ++decimals;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f s", decimals, t);
  return buf;
}

std::string format_length(double m) {
  if (!std::isfinite(m)) return "n/a";
  const double a = std::fabs(m);
  if (a >= 1) return fixed_significant(m, 3) + " m";
  if (a >= 1e-4) return fixed_significant(m * 1e3, 3) + " mm";
  return fixed_significant(m * 1e6, 3) + (unicode_text() ? " µm" : " um");
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    if (std::isfinite(lo)) out.push_back(lo);
    return out;
  }
  const double rough = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(rough)));
  const double r = rough / mag;
  const double nice = r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10;
  const double step = nice * mag;
  const double eps = step * 1e-6;
  for (double t = std::ceil((lo - eps) / step) * step; t <= hi + eps; t += step)
    out.push_back(std::fabs(t) < eps ? 0.0 : t);
  return out;
}

std::vector<double> log_ticks(double lo, double hi, int max_labels) {
  std::vector<double> out;
  if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) return out;
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  if (e1 < e0) return out;
  const int most = std::max(2, max_labels);
  // Exponents k * step in [e0, e1]; floor division for negative exponents.
  auto first_multiple = [](int e, int step) { return e >= 0 ? (e + step - 1) / step : -((-e) / step); };
  auto last_multiple = [](int e, int step) { return e >= 0 ? e / step : -((-e + step - 1) / step); };
  for (int scale = 1;; scale *= 10) {
    for (int m : {1, 2, 3, 5}) {
      const int step = m * scale;
      const int k0 = first_multiple(e0, step), k1 = last_multiple(e1, step);
      if (k1 - k0 + 1 > most) continue;
      if (k1 - k0 + 1 >= 2 || e0 == e1) {
        for (int k = k0; k <= k1; ++k) out.push_back(std::pow(10.0, k * step));
      } else {
        out = {std::pow(10.0, e0), std::pow(10.0, e1)};
      }
      return out;
    }
  }
}

// --------------------------------------------------------------- geometry

void append_rect(vtkPolyData* into, double x0, double y0, double x1, double y1) {
  vtkPoints* pts = into->GetPoints();
  if (pts == nullptr) {
    vtkNew<vtkPoints> p;
    into->SetPoints(p);
    pts = into->GetPoints();
  }
  if (into->GetPolys() == nullptr || into->GetPolys()->GetNumberOfCells() == 0) {
    vtkNew<vtkCellArray> c;
    into->SetPolys(c);
  }
  const vtkIdType a = pts->InsertNextPoint(x0, y0, 0);
  const vtkIdType b = pts->InsertNextPoint(x1, y0, 0);
  const vtkIdType c = pts->InsertNextPoint(x1, y1, 0);
  const vtkIdType d = pts->InsertNextPoint(x0, y1, 0);
  const vtkIdType ids[4] = {a, b, c, d};
  into->GetPolys()->InsertNextCell(4, ids);
}

vtkSmartPointer<vtkActor2D> make_2d_actor(vtkPolyData* pixels, const Rgb& color, double opacity,
                                          double line_width) {
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(pixels);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color.r, color.g, color.b);
  actor->GetProperty()->SetOpacity(opacity);
  actor->GetProperty()->SetLineWidth(static_cast<float>(line_width));
  return actor;
}

vtkSmartPointer<vtkActor> make_flat_actor(vtkPolyData* data, const std::vector<Rgb>* cell_colors,
                                          const Rgb& color, double opacity) {
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(data);
  vtkNew<vtkPolyDataMapper> mapper;
  if (cell_colors != nullptr && static_cast<vtkIdType>(cell_colors->size()) == copy->GetNumberOfCells()) {
    // Only the colours travel with the copy: other arrays are not needed here.
    copy->GetCellData()->Initialize();
    copy->GetPointData()->Initialize();
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName("polygran_rgb");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(copy->GetNumberOfCells());
    for (vtkIdType c = 0; c < copy->GetNumberOfCells(); ++c) {
      const Rgb& k = (*cell_colors)[static_cast<std::size_t>(c)];
      rgb->SetTypedTuple(c, std::array<unsigned char, 3>{k.r8(), k.g8(), k.b8()}.data());
    }
    copy->GetCellData()->AddArray(rgb);
    mapper->SetScalarModeToUseCellFieldData();
    mapper->SelectColorArray("polygran_rgb");
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  mapper->SetInputData(copy);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* p = actor->GetProperty();
  p->LightingOff();
  p->SetColor(color.r, color.g, color.b);
  p->SetOpacity(opacity);
  return actor;
}

// ----------------------------------------------------------- SceneFigure

SceneFigure::SceneFigure(const FigureOptions& options, const Layout& layout) {
  if (layout.worlds.empty()) throw std::invalid_argument("SceneFigure: no scene");
  if (options.width < kMinFigureWidth)
    throw std::invalid_argument("FigureOptions::width = " + std::to_string(options.width) + " px; expected at least " +
                                std::to_string(kMinFigureWidth));
  const int W = options.width;
  font_ = font_pixels(options.font_pt, options.print_width_cm, W);
  margin_ = std::max(4, static_cast<int>(std::lround(0.6 * font_)));
  title_height_ = layout.titles ? static_cast<int>(std::lround(1.6 * font_)) : 0;
  // Bottom strip, from the bottom: caption lines, scale bar, gap.
  {
    const int room = W - 2 * margin_;
    caption_size_ = font_;
    if (!layout.caption.empty()) {
      std::vector<std::string> parts;
      const std::string sep = "  |  ";
      for (std::size_t a = 0;;) {
        const std::size_t b = layout.caption.find(sep, a);
        parts.push_back(layout.caption.substr(a, b == std::string::npos ? std::string::npos : b - a));
        if (b == std::string::npos) break;
        a = b + sep.size();
      }
      auto wrap = [&](int size) {
        std::vector<std::string> lines;
        for (const std::string& part : parts) {
          if (!lines.empty() && text_extent(lines.back() + sep + part, size)[0] <= room)
            lines.back() += sep + part;
          else
            lines.push_back(part);
        }
        return lines;
      };
      const int min_size = std::max(8, static_cast<int>(std::lround(0.85 * font_)));
      for (caption_size_ = font_;; --caption_size_) {
        caption_lines_ = wrap(caption_size_);
        bool fits = caption_lines_.size() <= 3;
        for (const std::string& l : caption_lines_) fits = fits && text_extent(l, caption_size_)[0] <= room;
        if (fits || caption_size_ <= 8) break;
        if (caption_size_ <= min_size && caption_lines_.size() <= 3) {
          // Long single parts: shrink further rather than wrap more.
          bool wide = false;
          for (const std::string& l : caption_lines_) wide = wide || text_extent(l, caption_size_)[0] > room;
          if (!wide) break;
        }
      }
    }
    const double line = 1.25 * caption_size_;
    const double caption_h = caption_lines_.empty() ? 0 : 0.45 * font_ + caption_lines_.size() * line;
    if (layout.scale_bar) {
      bar_y_ = static_cast<int>(std::lround(caption_h + 0.5 * font_));
      strip_ = static_cast<int>(std::lround(bar_y_ + 0.3 * font_ + 0.8 * font_));
    } else {
      bar_y_ = 0;
      strip_ = caption_lines_.empty() ? margin_ : static_cast<int>(std::lround(caption_h + 0.6 * font_));
    }
  }
  colorbar_width_ = layout.colorbar ? static_cast<int>(std::lround(7.0 * font_)) : 0;

  const int n = static_cast<int>(layout.worlds.size());
  const int gap = margin_;
  const double slot_w =
      (W - 2.0 * margin_ - colorbar_width_ - (n - 1) * static_cast<double>(gap)) / n;
  double max_wh = 0;
  double ppm = 1e300;
  for (const Rect& r : layout.worlds) {
    if (r.empty()) throw std::invalid_argument("SceneFigure: empty world rectangle");
    ppm = std::min(ppm, slot_w / r.width());
    max_wh = std::max(max_wh, r.height());
  }
  const int fixed_h = strip_ + title_height_ + margin_;
  int H = options.height;
  if (H <= 0) {
    const int cap = 3 * W;
    if (fixed_h + max_wh * ppm > cap) ppm = (cap - fixed_h) / max_wh;
    H = static_cast<int>(std::ceil(fixed_h + max_wh * ppm));
  } else {
    ppm = std::min(ppm, (H - fixed_h) / max_wh);
  }
  if (!(ppm > 0)) throw std::invalid_argument("SceneFigure: image too small for its margins");

  // VTK 9.1's FXAA draws the scene black on a multisampled framebuffer: one or the other.
  canvas_ = std::make_unique<OffscreenCanvas>(W, H, options.fxaa ? 0 : options.multisamples);
  vtkRenderWindow* win = canvas_->window();
  win->SetNumberOfLayers(2);
  background_ = vtkSmartPointer<vtkRenderer>::New();
  background_->SetBackground(palette::white.r, palette::white.g, palette::white.b);
  background_->SetLayer(0);
  background_->InteractiveOff();
  win->AddRenderer(background_);

  const int area_y0 = strip_;
  const int area_h = H - fixed_h;
  for (int i = 0; i < n; ++i) {
    const Rect& r = layout.worlds[static_cast<std::size_t>(i)];
    SceneView v;
    v.width = std::max(1, static_cast<int>(std::lround(r.width() * ppm)));
    v.height = std::max(1, static_cast<int>(std::lround(r.height() * ppm)));
    const double slot_x0 = margin_ + i * (slot_w + gap);
    v.x0 = static_cast<int>(std::lround(slot_x0 + 0.5 * (slot_w - v.width)));
    v.y0 = static_cast<int>(std::lround(area_y0 + 0.5 * (area_h - v.height)));
    v.pixels_per_metre = ppm;
    const double cx = 0.5 * (r.xmin + r.xmax), cy = 0.5 * (r.ymin + r.ymax);
    v.world = {cx - 0.5 * v.width / ppm, cx + 0.5 * v.width / ppm, cy - 0.5 * v.height / ppm,
               cy + 0.5 * v.height / ppm};
    views_.push_back(v);

    auto ren = vtkSmartPointer<vtkRenderer>::New();
    ren->SetLayer(0);
    ren->SetBackground(palette::white.r, palette::white.g, palette::white.b);
    ren->SetViewport(static_cast<double>(v.x0) / W, static_cast<double>(v.y0) / H,
                     static_cast<double>(v.x0 + v.width) / W,
                     static_cast<double>(v.y0 + v.height) / H);
    ren->SetUseFXAA(options.fxaa);
    ren->InteractiveOff();
    vtkCamera* cam = ren->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(cx, cy, 0);
    cam->SetPosition(cx, cy, 1);
    cam->SetViewUp(0, 1, 0);
    cam->SetParallelScale(0.5 * v.height / ppm);
    cam->SetClippingRange(0.5, 1.5);
    win->AddRenderer(ren);
    scene_renderers_.push_back(ren);
  }

  overlay_ = vtkSmartPointer<vtkRenderer>::New();
  overlay_->SetLayer(1);
  overlay_->InteractiveOff();
  win->AddRenderer(overlay_);
  draw_caption();
}

void SceneFigure::draw_caption() {
  if (caption_lines_.empty()) return;
  const double x0 = views_.front().x0;
  const double line = 1.25 * caption_size_;
  const std::size_t n = caption_lines_.size();
  for (std::size_t k = 0; k < n; ++k)
    add_text(caption_lines_[k], x0, std::round(0.45 * font_ + (n - 1 - k) * line), caption_size_,
             palette::text, 0, 0);
}

SceneFigure::~SceneFigure() = default;

vtkRenderer* SceneFigure::scene(int i) const { return scene_renderers_.at(static_cast<std::size_t>(i)); }
vtkRenderer* SceneFigure::overlay() const { return overlay_; }

void SceneFigure::add_text(const std::string& s, double x, double y, int size_px, const Rgb& color,
                           int hjust, int vjust, bool bold, double orientation) {
  detail::add_text(overlay_, s, x, y, size_px, color, hjust, vjust, bold, orientation);
}

void SceneFigure::add_titles(const std::vector<std::string>& titles) {
  int size = font_;
  for (std::size_t i = 0; i < titles.size() && i < views_.size(); ++i)
    while (size > 8 && text_extent(titles[i], size, true)[0] > views_[i].width) --size;
  for (std::size_t i = 0; i < titles.size() && i < views_.size(); ++i) {
    const SceneView& v = views_[i];
    add_text(titles[i], v.x0 + 0.5 * v.width, v.y0 + v.height + 0.35 * font_, size, palette::text, 1, 0,
             true);
  }
}

void SceneFigure::add_scale_bar(double d) {
  if (!(d > 0) || views_.empty()) return;
  const SceneView& v = views_.front();
  const double px_per_d = d * v.pixels_per_metre;
  static const int counts[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000};
  int count = 1;
  for (int c : counts)
    if (c * px_per_d <= 0.25 * v.width) count = c;
  const double length = count * px_per_d;
  const double thickness = std::max(3.0, std::round(0.3 * font_));
  const double x0 = v.x0;
  const double y0 = bar_y_;
  vtkNew<vtkPolyData> bar;
  append_rect(bar, x0, y0, x0 + length, y0 + thickness);
  overlay_->AddActor2D(make_2d_actor(bar, palette::text));
  const std::string what = count == 1 ? "1 particle diameter" : std::to_string(count) + " particle diameters";
  add_text(what + " (d = " + format_length(d) + ")", x0 + length + 0.5 * font_, y0 + 0.5 * thickness,
           static_cast<int>(std::lround(0.85 * font_)), palette::text, 0, 1);
}

void SceneFigure::add_colorbar(vtkLookupTable* lut, double lo, double hi, bool log_scale,
                               bool discrete, const std::string& title, bool open_below) {
  if (colorbar_width_ == 0 || views_.empty()) return;
  const SceneView& v = views_.back();
  const double bar_w = 0.8 * font_;
  const double x0 = canvas_->width() - colorbar_width_ + 0.4 * font_;
  const double y0 = v.y0 + 0.06 * v.height;
  const double y1 = v.y0 + 0.94 * v.height;
  const int label_size = static_cast<int>(std::lround(0.85 * font_));
  if (!(hi > lo)) hi = lo + (discrete ? 0 : 1);

  // Colours: one block per integer class, or 128 slices of the map.
  vtkNew<vtkPolyData> blocks;
  std::vector<Rgb> colors;
  std::vector<std::pair<double, std::string>> labels;  // (y, text)
  auto colour_of = [&](double value) {
    double rgb[3];
    lut->GetColor(value, rgb);
    return Rgb{rgb[0], rgb[1], rgb[2]};
  };
  if (discrete) {
    const int first = static_cast<int>(std::lround(lo)), last = static_cast<int>(std::lround(hi));
    const int classes = last - first + 1;
    const double h = (y1 - y0) / classes;
    const int every = std::max(1, static_cast<int>(std::ceil(classes / 12.0)));
    for (int k = 0; k < classes; ++k) {
      append_rect(blocks, x0, y0 + k * h, x0 + bar_w, y0 + (k + 1) * h);
      colors.push_back(colour_of(first + k));
      if (k % every == 0) labels.emplace_back(y0 + (k + 0.5) * h, std::to_string(first + k));
    }
  } else {
    const int slices = 128;
    const double h = (y1 - y0) / slices;
    for (int k = 0; k < slices; ++k) {
      const double f = (k + 0.5) / slices;
      const double value = log_scale ? std::pow(10.0, std::log10(lo) + f * (std::log10(hi) - std::log10(lo)))
                                     : lo + f * (hi - lo);
      append_rect(blocks, x0, y0 + k * h, x0 + bar_w, y0 + (k + 1) * h + 0.5);
      colors.push_back(colour_of(value));
    }
    auto y_of = [&](double value) {
      const double f = log_scale ? (std::log10(value) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                                 : (value - lo) / (hi - lo);
      return y0 + f * (y1 - y0);
    };
    if (log_scale && lo > 0) {
      // Decades apart by at least 2.5 label heights, and never more than 7:
      // a field over 23 decades is labelled every 5th.
      const int fit = static_cast<int>((y1 - y0) / (2.5 * label_size)) + 1;
      for (double t : log_ticks(lo, hi, std::min(7, fit))) labels.emplace_back(y_of(t), format_number(t, 2));
      if (labels.size() < 2) {
        labels.clear();
        labels.emplace_back(y0, format_number(lo, 2));
        labels.emplace_back(y1, format_number(hi, 2));
      }
      if (open_below) {
        // The lowest label is lo's, marked as a bound; a tick too close
        // above it gives way.
        if (std::abs(labels.front().first - y0) > 0.5) {
          while (!labels.empty() && labels.front().first - y0 < 1.5 * label_size) labels.erase(labels.begin());
          labels.insert(labels.begin(), {y0, format_number(lo, 2)});
        }
        labels.front().second = (unicode_text() ? "≤ " : "<= ") + labels.front().second;
      }
    } else {
      const std::vector<double> ticks = nice_ticks(lo, hi, 5);
      const std::vector<std::string> text = linear_tick_labels(ticks);
      for (std::size_t k = 0; k < ticks.size(); ++k) labels.emplace_back(y_of(ticks[k]), text[k]);
    }
  }
  // Colour blocks are drawn as a flat 2D actor with one colour per cell.
  {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    rgb->SetName("rgb");
    for (const Rgb& c : colors) {
      const unsigned char t[3] = {c.r8(), c.g8(), c.b8()};
      rgb->InsertNextTypedTuple(t);
    }
    blocks->GetCellData()->SetScalars(rgb);
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(blocks);
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
    vtkNew<vtkActor2D> actor;
    actor->SetMapper(mapper);
    overlay_->AddActor2D(actor);
  }
  // Outline and tick marks.
  vtkNew<vtkPolyData> frame;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  frame->SetPoints(pts);
  frame->SetLines(lines);
  auto line = [&](double ax, double ay, double bx, double by) {
    const vtkIdType ids[2] = {pts->InsertNextPoint(ax, ay, 0), pts->InsertNextPoint(bx, by, 0)};
    lines->InsertNextCell(2, ids);
  };
  line(x0, y0, x0 + bar_w, y0);
  line(x0 + bar_w, y0, x0 + bar_w, y1);
  line(x0 + bar_w, y1, x0, y1);
  line(x0, y1, x0, y0);
  int widest = 0;
  colorbar_labels_.clear();
  for (const auto& [y, text] : labels) {
    colorbar_labels_.push_back(text);
    if (!discrete) line(x0 + bar_w, y, x0 + bar_w + 0.25 * font_, y);
    add_text(text, x0 + bar_w + 0.4 * font_, y, label_size, palette::text, 0, 1);
    widest = std::max(widest, text_extent(text, label_size)[0]);
  }
  overlay_->AddActor2D(make_2d_actor(frame, palette::text, 1.0, std::max(1.0, font_ / 20.0)));
  if (!title.empty()) {
    int size = font_;
    while (size > 8 && text_extent(title, size)[0] > (y1 - y0)) --size;
    const double tx = std::min<double>(x0 + bar_w + 0.6 * font_ + widest + 0.7 * size,
                                       canvas_->width() - 0.6 * size);
    add_text(title, tx, 0.5 * (y0 + y1), size, palette::text, 1, 1, false, 90);
  }
}

Figure SceneFigure::finish() {
  Figure f;
  f.image = canvas_->capture();
  f.views = views_;
  f.colorbar_labels = colorbar_labels_;
  f.caption_lines = caption_lines_;
  return f;
}

std::string frame_caption(const std::string& series, double k_coh, double time, int frame,
                          const std::string& extra) {
  std::vector<std::string> parts;
  if (!series.empty()) parts.push_back(series);
  if (std::isfinite(k_coh)) parts.push_back("k_coh = " + format_number(k_coh, 3) + " N/m");
  if (std::isfinite(time)) parts.push_back("t = " + format_time(time));
  if (frame >= 0) parts.push_back("frame " + std::to_string(frame));
  if (!extra.empty()) parts.push_back(extra);
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "  |  " : "") + parts[i];
  return out;
}

}  // namespace detail
}  // namespace polygran::vis
