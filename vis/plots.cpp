#include "vis/plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRect.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>

#include "vis/figure_builder.h"
#include "vis/offscreen_context.h"

namespace fs = std::filesystem;

namespace polygran::vis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string base_name(const std::string& column) {
  const auto bracket = column.find('[');
  return trim(bracket == std::string::npos ? column : column.substr(0, bracket));
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

// "d^2" -> "d²" where the font has it.
std::string pretty_unit(std::string u) {
  if (u == "d") return "particle diameters";
  if (!detail::unicode_text()) return u;
  const std::pair<const char*, const char*> subs[] = {{"^2", "²"}, {"^3", "³"}, {"^-1", "⁻¹"}};
  for (const auto& [from, to] : subs) {
    for (auto p = u.find(from); p != std::string::npos; p = u.find(from)) u.replace(p, std::string(from).size(), to);
  }
  return u;
}

std::string with_unit(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " (" + pretty_unit(unit) + ")";
}

// The legend: a box with one entry per plotted series, its symbol drawn by
// the plot itself (vtkPlot::PaintLegend) and its label typeset (the chart's
// own vtkChartLegend draws labels as plain strings, "k_coh" with its
// underscore). The box is that of vtkChartLegend: the widest label, the
// symbol and the padding; rows of the line height plus the padding.
class TypesetLegend : public vtkContextItem {
public:
  static TypesetLegend* New();
  vtkTypeMacro(TypesetLegend, vtkContextItem)
  std::vector<vtkPlot*> plots;  // one entry each, labelled by vtkPlot::GetLabel
  float x = 0, y = 0;           // lower left corner of the box, px
  int font = 12, padding = 4, symbol_width = 20;

  int row_height() const { return detail::text_extent("Tgyf", font)[1]; }
  // The box's size in px.
  std::array<int, 2> size() const {
    int widest = 0;
    for (vtkPlot* p : plots) widest = std::max(widest, detail::text_extent(p->GetLabel(), font)[0]);
    return {widest + 2 * padding + symbol_width, static_cast<int>(plots.size()) * (row_height() + padding) + padding};
  }

  bool Paint(vtkContext2D* painter) override {
    const std::array<int, 2> box = size();
    const int row = row_height();
    vtkNew<vtkPen> pen;
    pen->SetColor(180, 180, 180);
    vtkNew<vtkBrush> brush;
    brush->SetColor(255, 255, 255, 235);
    painter->ApplyPen(pen);
    painter->ApplyBrush(brush);
    const float x0 = std::floor(x), y0 = std::floor(y);
    painter->DrawRect(x0, y0, static_cast<float>(box[0]), static_cast<float>(box[1]));
    vtkNew<vtkTextProperty> text;
    for (std::size_t i = 0; i < plots.size(); ++i) {
      const float bottom = y0 + box[1] - padding - row - static_cast<float>(i) * (row + padding);
      vtkRectf symbol(x0 + padding, bottom, static_cast<float>(symbol_width - 3), static_cast<float>(row));
      plots[i]->PaintLegend(painter, symbol, 0);
      for (const detail::LaidOutText::Piece& p : detail::lay_out(plots[i]->GetLabel(), font).pieces) {
        detail::style_text(text, p.size_px, palette::text);
        painter->ApplyTextProp(text);
        painter->DrawString(x0 + padding + symbol_width + p.dx, bottom + p.dy, p.text);
      }
    }
    return true;
  }
};
vtkStandardNewMacro(TypesetLegend);

const int kMarkers[] = {vtkPlotPoints::CIRCLE, vtkPlotPoints::SQUARE, vtkPlotPoints::DIAMOND,
                        vtkPlotPoints::PLUS, vtkPlotPoints::CROSS};

PlotOptions sweep_defaults(PlotOptions o, const Table& t, const std::string& k_coh) {
  if (o.x_label.empty()) {
    if (o.x_scale == 1) o.x_scale = 1e-5;
    const std::string unit = t.has(k_coh) ? t.unit(k_coh) : "";
    const std::string u = unit.empty() ? "N/m" : unit;
    if (std::fabs(o.x_scale - 1e-5) < 1e-12)
      o.x_label = "k_coh (" + std::string(detail::unicode_text() ? "10⁵ " : "1e5 ") + u + ")";
    else
      o.x_label = with_unit("k_coh", u);
  }
  return o;
}

// The values y can take, in the data's units (y_scale applied), unless given.
void default_y_bounds(PlotOptions& o, double lo, double hi) {
  if (o.y_bounds.first != -kInf || o.y_bounds.second != kInf || !(o.y_scale > 0)) return;
  o.y_bounds = {lo * o.y_scale, hi * o.y_scale};
}

Figure sweep_plot(const Table& sweep, const std::string& k_coh, const std::vector<std::string>& ys,
                  const std::vector<std::string>& labels, PlotOptions o,
                  const std::string& default_title, const std::string& default_y_label,
                  const std::string& default_unit, std::pair<double, double> y_bounds) {
  o = sweep_defaults(std::move(o), sweep, k_coh);
  default_y_bounds(o, y_bounds.first, y_bounds.second);
  if (o.title.empty()) o.title = default_title;
  if (o.y_label.empty()) {
    const std::string unit = sweep.unit(ys.front());
    o.y_label = with_unit(default_y_label, unit.empty() ? default_unit : unit);
  }
  return plot_xy(table_series(sweep, k_coh, ys, labels, PlotSeries::Style::Points, o.group_by), o);
}

}  // namespace

// ------------------------------------------------------------------ Table

int Table::find(const std::string& name) const {
  const std::string want = trim(name);
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == want) return static_cast<int>(i);
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (base_name(columns[i]) == base_name(want)) return static_cast<int>(i);
  return -1;
}

static int require(const Table& t, const std::string& name) {
  const int i = t.find(name);
  if (i < 0) {
    std::string have;
    for (const std::string& c : t.columns) have += (have.empty() ? "" : ", ") + c;
    throw std::invalid_argument("table has no column '" + name + "' (columns: " + have + ")");
  }
  return i;
}

std::string Table::unit(const std::string& name) const {
  const std::string& c = columns[static_cast<std::size_t>(require(*this, name))];
  const auto a = c.find('['), b = c.rfind(']');
  return a == std::string::npos || b == std::string::npos || b < a ? "" : c.substr(a + 1, b - a - 1);
}

std::vector<double> Table::numbers(const std::string& name) const {
  const std::size_t i = static_cast<std::size_t>(require(*this, name));
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) {
    double v = std::nan("");
    if (i < row.size() && !row[i].empty()) {
      char* end = nullptr;
      const double d = std::strtod(row[i].c_str(), &end);
      if (end != row[i].c_str() && trim(end).empty()) v = d;
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Table::strings(const std::string& name) const {
  const std::size_t i = static_cast<std::size_t>(require(*this, name));
  std::vector<std::string> out;
  for (const auto& row : rows) out.push_back(i < row.size() ? row[i] : std::string());
  return out;
}

Table parse_csv(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> cells = split_csv_line(line);
    if (header) {
      t.columns = std::move(cells);
      header = false;
    } else {
      cells.resize(t.columns.size());
      t.rows.push_back(std::move(cells));
    }
  }
  return t;
}

Table read_csv(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  std::stringstream buf;
  buf << in.rdbuf();
  Table t = parse_csv(buf.str());
  if (t.columns.empty()) throw std::runtime_error(csv.string() + " has no header line");
  return t;
}

// ------------------------------------------------------------------ plots

std::vector<PlotSeries> table_series(const Table& table, const std::string& x,
                                     const std::vector<std::string>& ys,
                                     const std::vector<std::string>& labels,
                                     PlotSeries::Style style, const std::string& group_by) {
  const std::vector<double> xs = table.numbers(x);
  std::vector<std::string> groups(table.rows.size());
  std::vector<std::string> order;  // group values in order of appearance
  const bool grouped = !group_by.empty() && table.has(group_by);
  if (grouped) groups = table.strings(group_by);
  for (const std::string& g : groups)
    if (std::find(order.begin(), order.end(), g) == order.end()) order.push_back(g);
  std::vector<PlotSeries> out;
  for (std::size_t k = 0; k < ys.size(); ++k) {
    const std::vector<double> yv = table.numbers(ys[k]);
    const std::string label = k < labels.size() && !labels[k].empty() ? labels[k] : base_name(ys[k]);
    for (const std::string& g : order) {
      PlotSeries s;
      s.style = style;
      s.label = grouped ? (ys.size() > 1 ? label + " (" + g + ")" : g) : label;
      for (std::size_t r = 0; r < xs.size(); ++r) {
        if (groups[r] != g || !std::isfinite(xs[r]) || !std::isfinite(yv[r])) continue;
        s.x.push_back(xs[r]);
        s.y.push_back(yv[r]);
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::pair<double, double> axis_range(double lo, double hi, bool log,
                                     const std::optional<std::pair<double, double>>& given, bool from_zero,
                                     std::pair<double, double> bounds) {
  if (given && given->second > given->first) {
    if (!log) return *given;
    if (given->first > 0) return std::make_pair(std::log10(given->first), std::log10(given->second));
  }
  if (lo > hi) return std::make_pair(0.0, 1.0);  // no data
  if (!(hi > lo)) {
    if (log) return std::make_pair(lo - 0.5, hi + 0.5);
    // No spread: a span around the value that the quantity can have
    // (a fraction of 0 gets 0..100 %, not -1..1 %), padded like data.
    if (from_zero && lo >= 0) bounds.first = std::max(bounds.first, 0.0);
    const double v = lo;
    if (std::isfinite(bounds.first) && std::isfinite(bounds.second) && bounds.first <= v && v <= bounds.second &&
        bounds.second > bounds.first) {
      lo = bounds.first, hi = bounds.second;
    } else {
      const double h = v == 0 ? 1.0 : 0.1 * std::fabs(v);
      lo = v - h, hi = v + h;
      if (v >= bounds.first) lo = std::max(lo, bounds.first);
      if (v <= bounds.second) hi = std::min(hi, bounds.second);
      if (!(hi > lo)) lo = v - h, hi = v + h;  // the value is outside its bounds
    }
  }
  const double pad = 0.05 * (hi - lo);
  double a = lo - pad, b = hi + pad;
  if (!log && from_zero && lo >= 0 && a < 0) a = 0 - 0.02 * (hi - lo);
  return std::make_pair(a, b);
}

Figure plot_xy(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  if (o.width < kMinPlotWidth || o.height < kMinPlotHeight)
    throw std::invalid_argument("PlotOptions: " + std::to_string(o.width) + " x " + std::to_string(o.height) +
                                " px; expected at least " + std::to_string(kMinPlotWidth) + " x " +
                                std::to_string(kMinPlotHeight));
  const int W = o.width, H = o.height;
  const int font = font_pixels(o.font_pt, o.print_width_cm, W);
  const int tick_font = static_cast<int>(std::lround(0.85 * font));

  // Points in plot space: scaled, and log10 on log axes (VTK's own log axes
  // are not used: they mislay lines in 9.1; ticks are ours in any case).
  struct Prepared {
    std::string label;
    PlotSeries::Style style;
    std::vector<std::pair<double, double>> pts;
  };
  std::vector<Prepared> prepared;
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    Prepared p{s.label.empty() ? "series " + std::to_string(k + 1) : s.label, s.style, {}};
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      double x = s.x[i] * o.x_scale, y = s.y[i] * o.y_scale;
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if ((o.log_x && x <= 0) || (o.log_y && y <= 0)) continue;
      if (o.log_x) x = std::log10(x);
      if (o.log_y) y = std::log10(y);
      p.pts.emplace_back(x, y);
      xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
    }
    if (p.style != PlotSeries::Style::Points) std::sort(p.pts.begin(), p.pts.end());
    prepared.push_back(std::move(p));
  }
  // A series' legend entry. (The legend leaves 3 px between a line
  // sample and its label: a space keeps the thick lines off the text.)
  auto legend_label = [](const Prepared& p) { return " " + p.label; };
  const auto xr = axis_range(xlo, xhi, o.log_x, o.x_range, true);
  const auto yr = axis_range(ylo, yhi, o.log_y, o.y_range, false, o.y_bounds);

  // Ticks: positions in plot space and their labels.
  auto make_ticks = [&](std::pair<double, double> r, bool log, int target) {
    std::vector<std::pair<double, std::string>> ticks;
    if (log) {
      const int e0 = static_cast<int>(std::floor(r.first)), e1 = static_cast<int>(std::ceil(r.second));
      const bool minor = e1 - e0 <= 5;
      const bool few = r.second - r.first <= 2.5;
      // Within about a decade (wavenumbers 1 to 5, say) every minor tick is
      // labelled: 2 and 5 alone would leave most of the axis unnamed.
      const bool within_decade = r.second - r.first <= 1.05;
      for (int e = e0; e <= e1; ++e) {
        for (int m = 1; m <= 9; ++m) {
          const double pos = e + std::log10(static_cast<double>(m));
          if (pos < r.first - 1e-9 || pos > r.second + 1e-9) continue;
          if (m == 1) {
            const double v = std::pow(10.0, e);
            ticks.emplace_back(pos, few ? detail::format_number(v) : detail::power_of_ten(e));
          } else if (minor) {
            const bool label = within_decade || (few && (m == 2 || m == 5));
            ticks.emplace_back(pos, label ? detail::format_number(m * std::pow(10.0, e)) : std::string());
          }
        }
      }
    } else {
      const std::vector<double> t = detail::nice_ticks(r.first, r.second, target);
      const std::vector<std::string> text = detail::linear_tick_labels(t);
      for (std::size_t k = 0; k < t.size(); ++k) ticks.emplace_back(t[k], text[k]);
    }
    return ticks;
  };
  const auto xticks = make_ticks(xr, o.log_x, std::clamp(W / (7 * font), 3, 8));
  const auto yticks = make_ticks(yr, o.log_y, std::clamp(H / (3 * font), 3, 8));

  // Layout of the plot rectangle.
  int widest_y = 0, last_x = 0;
  for (const auto& [pos, label] : yticks) widest_y = std::max(widest_y, detail::text_extent(label, tick_font)[0]);
  for (const auto& [pos, label] : xticks)
    if (!label.empty()) last_x = detail::text_extent(label, tick_font)[0];
  const int margin = std::max(6, static_cast<int>(std::lround(0.5 * font)));
  const int tick_len = std::max(4, static_cast<int>(std::lround(0.3 * font)));
  const int left = margin + (o.y_label.empty() ? 0 : static_cast<int>(1.4 * font)) + widest_y + tick_len +
                   static_cast<int>(0.5 * font);
  const int bottom = margin + (o.x_label.empty() ? 0 : static_cast<int>(1.4 * font)) +
                     static_cast<int>(1.2 * tick_font) + tick_len + static_cast<int>(0.3 * font);
  const int top = margin + (o.title.empty() ? static_cast<int>(0.5 * font) : static_cast<int>(1.7 * font));
  const int right = std::max(margin + last_x / 2, font);

  Figure figure;
  for (const auto& [pos, label] : xticks)
    if (!label.empty()) figure.x_tick_labels.push_back(label);
  for (const auto& [pos, label] : yticks)
    if (!label.empty()) figure.y_tick_labels.push_back(label);
  OffscreenCanvas canvas(W, H, o.multisamples);
  {
    // The view holds the canvas's window: it lives in this scope only.
    vtkNew<vtkContextView> view;
    view->SetRenderWindow(canvas.window());
    view->GetRenderer()->SetBackground(1, 1, 1);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetLayoutStrategy(vtkChart::AXES_TO_RECT);
    chart->SetSize(vtkRectf(static_cast<float>(left), static_cast<float>(bottom),
                            static_cast<float>(W - left - right), static_cast<float>(H - bottom - top)));
    // The chart is given coordinates relative to the axis ranges, 0 .. 1:
    // VTK 9.1 shifts and scales the coordinates of a narrow span far from
    // zero itself, and lost the points of two runs 0.3% apart (3.18 and
    // 3.17) that way. The ticks are ours, so the labels keep the values.
    auto relative = [](double v, std::pair<double, double> r) { return (v - r.first) / (r.second - r.first); };
    // The axis titles are drawn by us below: VTK places them over wide tick labels.
    auto setup_axis = [&](vtkAxis* axis, std::pair<double, double> r,
                          const std::vector<std::pair<double, std::string>>& ticks) {
      axis->SetTitle("");
      axis->SetTitleVisible(false);
      detail::style_text(axis->GetLabelProperties(), tick_font, palette::text);
      axis->GetPen()->SetColor(palette::text.r8(), palette::text.g8(), palette::text.b8());
      axis->GetPen()->SetWidth(std::max(1.0f, font / 18.0f));
      axis->SetGridVisible(true);
      axis->GetGridPen()->SetColor(225, 225, 225);
      axis->GetGridPen()->SetWidth(std::max(1.0f, font / 24.0f));
      axis->SetTickLength(static_cast<float>(tick_len));
      axis->SetLabelOffset(static_cast<float>(0.3 * font));
      axis->SetBehavior(vtkAxis::FIXED);
      axis->SetRange(0.0, 1.0);
      vtkNew<vtkDoubleArray> positions;
      vtkNew<vtkStringArray> labels;
      for (const auto& [pos, label] : ticks) {
        positions->InsertNextValue(relative(pos, r));
        labels->InsertNextValue(label);
      }
      axis->SetCustomTickPositions(positions, labels);
    };
    setup_axis(chart->GetAxis(vtkAxis::BOTTOM), xr, xticks);
    setup_axis(chart->GetAxis(vtkAxis::LEFT), yr, yticks);

    int plotted = 0;
    for (std::size_t k = 0; k < prepared.size(); ++k) {
      const Prepared& p = prepared[k];
      if (p.pts.empty()) continue;
      vtkNew<vtkTable> table;
      vtkNew<vtkDoubleArray> xa, ya;
      xa->SetName("x");
      ya->SetName(p.label.c_str());
      for (const auto& [x, y] : p.pts) {
        xa->InsertNextValue(relative(x, xr));
        ya->InsertNextValue(relative(y, yr));
      }
      table->AddColumn(xa);
      table->AddColumn(ya);
      vtkPlot* plot = chart->AddPlot(p.style == PlotSeries::Style::Points ? vtkChart::POINTS : vtkChart::LINE);
      plot->SetInputData(table, 0, 1);
      plot->SetLabel(legend_label(p));
      const Rgb c = palette::series(static_cast<int>(k));
      plot->SetColor(c.r8(), c.g8(), c.b8(), 255);
      plot->SetWidth(std::max(1.5f, font / 9.0f));
      if (auto* pp = vtkPlotPoints::SafeDownCast(plot)) {
        pp->SetMarkerStyle(p.style == PlotSeries::Style::Lines ? vtkPlotPoints::NONE : kMarkers[k % 5]);
        pp->SetMarkerSize(std::max(7.0f, 0.42f * font));
      }
      ++plotted;
    }
    // One line among several series (the others without data, e.g. runs
    // without modes) still needs its label: which run it is.
    if (o.legend && (plotted >= 2 || (plotted == 1 && series.size() >= 2))) {
      vtkNew<TypesetLegend> legend;
      legend->font = static_cast<int>(std::lround(0.8 * font));
      legend->symbol_width = static_cast<int>(std::lround(1.6 * font));
      legend->padding = std::max(4, font / 4);
      for (vtkIdType k = 0; k < chart->GetNumberOfPlots(); ++k) legend->plots.push_back(chart->GetPlot(k));
      // Placed inset from the axes so that they stay visible, in the
      // asked-for place unless data lie under it, else in the corner with
      // the fewest data under it (the preferred one first at a tie).
      const std::array<int, 2> box = legend->size();
      const double box_w = box[0], box_h = box[1];
      const double x0 = left, y0 = bottom, x1 = W - right, y1 = H - top;
      const double inset = std::max(4.0, font / 3.0);
      using C = PlotOptions::Corner;
      auto origin_of = [&](C c) {  // the box's lower left corner
        const double bx = (c == C::TopLeft || c == C::BottomLeft) ? x0 + inset : x1 - inset - box_w;
        const double by = c == C::Right ? 0.5 * (y0 + y1 - box_h)
                          : (c == C::TopLeft || c == C::TopRight) ? y1 - inset - box_h
                                                                  : y0 + inset;
        return std::make_pair(bx, by);
      };
      // Data under a box: the markers (with their size) and points along lines.
      const double reach = 0.5 * std::max(7.0f, 0.42f * font);
      auto to_pixels = [&](double x, double y) {
        return std::make_pair(x0 + (x - xr.first) / (xr.second - xr.first) * (x1 - x0),
                              y0 + (y - yr.first) / (yr.second - yr.first) * (y1 - y0));
      };
      auto covered = [&](C c) {
        const auto [bx, by] = origin_of(c);
        auto inside = [&](double px, double py) {
          return px > bx - reach && px < bx + box_w + reach && py > by - reach && py < by + box_h + reach;
        };
        int n = 0;
        for (const Prepared& p : prepared) {
          for (std::size_t i = 0; i < p.pts.size(); ++i) {
            const auto [px, py] = to_pixels(p.pts[i].first, p.pts[i].second);
            n += inside(px, py);
            if (p.style == PlotSeries::Style::Points || i + 1 == p.pts.size()) continue;
            const auto [qx, qy] = to_pixels(p.pts[i + 1].first, p.pts[i + 1].second);
            for (int m = 1; m < 8; ++m) n += inside(px + (qx - px) * m / 8.0, py + (qy - py) * m / 8.0);
          }
        }
        return n;
      };
      C best = o.legend_corner;
      int least = covered(best);
      for (const C c : {C::TopRight, C::TopLeft, C::BottomRight, C::BottomLeft}) {
        if (least == 0) break;
        const int n = covered(c);
        if (n < least) best = c, least = n;
      }
      const auto [bx, by] = origin_of(best);
      legend->x = static_cast<float>(bx);
      legend->y = static_cast<float>(by);
      view->GetScene()->AddItem(legend);
    }
    auto add_text = [&](const std::string& text, double x, double y, int size, bool bold, double angle) {
      detail::add_text(view->GetRenderer(), text, x, y, size, palette::text, 1, 1, bold, angle);
    };
    const double plot_cx = left + 0.5 * (W - left - right), plot_cy = bottom + 0.5 * (H - bottom - top);
    // The font size, from `size` down to 8 px, at which `text` fits in
    // `length` px: the title across the image, an axis title along its axis
    // (a long one reached into the title band).
    auto fitted = [&](const std::string& text, int size, int length, bool bold) {
      while (size > 8 && detail::text_extent(text, size, bold)[0] > length) --size;
      return size;
    };
    if (!o.x_label.empty())
      add_text(o.x_label, plot_cx, margin + 0.6 * font, fitted(o.x_label, font, W - left - right, false), false, 0);
    if (!o.y_label.empty())
      add_text(o.y_label, margin + 0.6 * font, plot_cy, fitted(o.y_label, font, H - bottom - top, false), false,
               90);
    // An empty plot says so (every value null, e.g. heap C before any grain
    // reached the collecting floor), rather than look like a failed drawing.
    if (plotted == 0) add_text("no data: every value is null or not finite", plot_cx, plot_cy, font, false, 0);
    if (!o.title.empty()) {
      const int size = fitted(o.title, static_cast<int>(std::lround(1.05 * font)), W - 2 * margin, true);
      detail::add_text(view->GetRenderer(), o.title, 0.5 * W, H - margin, size, palette::text, 1, 2, true);
    }
    figure.image = canvas.capture();
  }
  return figure;
}

Figure plot_angle_of_repose_AB(const Table& sweep, const SweepColumns& c, PlotOptions o) {
  o.legend_corner = PlotOptions::Corner::TopLeft;
  return sweep_plot(sweep, c.k_coh, {c.angle_A, c.angle_B}, {"region A", "region B"}, o,
                    "Angle of repose above the drain (A, B)", "angle of repose", "deg", {0, 90});
}

Figure plot_angle_of_repose_C(const Table& sweep, const SweepColumns& c, PlotOptions o) {
  o.legend_corner = PlotOptions::Corner::TopLeft;
  return sweep_plot(sweep, c.k_coh, {c.angle_C}, {"region C"}, o,
                    "Angle of repose below the drain (C)", "angle of repose", "deg", {0, 90});
}

Figure plot_contact_length(const Table& sweep, const SweepColumns& c, PlotOptions o) {
  o.legend_corner = PlotOptions::Corner::TopLeft;
  return sweep_plot(sweep, c.k_coh, {c.contact_length}, {"mean contact length"}, o,
                    "Contact length of neighbouring particles", "mean contact length", "", {0, kInf});
}

Figure plot_contacts_per_particle(const Table& sweep, const SweepColumns& c, PlotOptions o) {
  o.legend_corner = PlotOptions::Corner::TopLeft;
  return sweep_plot(sweep, c.k_coh, {c.contacts_per_particle}, {"contacts per particle"}, o,
                    "Average number of contacts (A, B, C)", "contacts per particle", "", {0, kInf});
}

Figure plot_persistence(const Table& sweep, const SweepColumns& c, PlotOptions o) {
  o.legend_corner = PlotOptions::Corner::TopLeft;
  bool fractions = true;
  for (double v : sweep.numbers(c.persistence))
    if (std::isfinite(v) && v > 1.0) fractions = false;
  if (o.y_scale == 1 && fractions) o.y_scale = 100;
  if (o.y_label.empty()) o.y_label = "still in contact (%)";
  return sweep_plot(sweep, c.k_coh, {c.persistence}, {"region C"}, o,
                    "Neighbours at the start still in contact at the end (region C)", "still in contact", "%",
                    {0, fractions ? 1 : 100});
}

Figure plot_spectra(const std::vector<LabelledTable>& runs, const std::string& x,
                    const std::string& y, PlotOptions o) {
  std::vector<PlotSeries> series;
  std::string x_unit, y_unit;
  for (const LabelledTable& run : runs) {
    PlotSeries s;
    s.label = run.label;
    s.style = PlotSeries::Style::Lines;
    const std::vector<double> xs = run.table.numbers(x), ys = run.table.numbers(y);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!(xs[i] > 0) || !(ys[i] > 0)) continue;
      s.x.push_back(xs[i]);
      s.y.push_back(ys[i]);
    }
    if (x_unit.empty()) x_unit = run.table.unit(x);
    if (y_unit.empty()) y_unit = run.table.unit(y);
    series.push_back(std::move(s));
  }
  o.log_x = o.log_y = true;
  o.legend_corner = PlotOptions::Corner::BottomLeft;
  if (o.title.empty()) o.title = kSpectraTitle;
  if (o.x_label.empty()) o.x_label = with_unit("wavenumber", x_unit.empty() ? "1/l" : x_unit);
  if (o.y_label.empty()) o.y_label = with_unit("power", y_unit);
  return plot_xy(series, o);
}

Figure plot_outflow(const std::vector<LabelledTable>& runs, const std::string& t,
                    const std::vector<std::string>& ys, PlotOptions o) {
  static const std::map<std::string, std::string> names = {
      {"below", "discharged (below the outlet)"}, {"above", "over the outlet (its middle half)"}};
  std::vector<PlotSeries> series;
  std::string t_unit;
  for (const LabelledTable& run : runs) {
    std::vector<std::string> labels;
    for (const std::string& y : ys) {
      auto it = names.find(base_name(y));
      const std::string what = it != names.end() ? it->second : base_name(y);
      labels.push_back(runs.size() > 1 ? (ys.size() > 1 ? run.label + ", " + what : run.label) : what);
    }
    for (PlotSeries& s : table_series(run.table, t, ys, labels, PlotSeries::Style::Lines))
      series.push_back(std::move(s));
    if (t_unit.empty()) t_unit = run.table.unit(t);
  }
  o.legend_corner = PlotOptions::Corner::Right;
  default_y_bounds(o, 0, kInf);  // particle counts
  if (o.title.empty()) o.title = "Outflow";
  if (o.x_label.empty()) o.x_label = with_unit("time", t_unit.empty() ? "s" : t_unit);
  // One quantity for several runs: the legend names the runs, the axis the quantity.
  if (o.y_label.empty()) {
    auto it = ys.size() == 1 ? names.find(base_name(ys[0])) : names.end();
    o.y_label = it != names.end() ? "particles " + it->second : "particles";
  }
  return plot_xy(series, o);
}

SweepAxis sweep_axis(const Table& sweep, const PlotOptions& base) {
  SweepAxis a;
  a.options = base;
  const std::vector<std::string> keys = sweep.has("key") ? sweep.strings("key") : std::vector<std::string>();
  if (!keys.empty()) a.varied = keys.front().substr(0, keys.front().find('='));
  a.over_k_coh = a.varied == "law.k_coh";
  const std::string unit = sweep.has("value") ? sweep.unit("value") : std::string();
  if (!a.over_k_coh) {
    a.numeric = false;
    if (sweep.has("value"))
      for (double v : sweep.numbers("value")) a.numeric |= std::isfinite(v);
    a.columns.k_coh = "value";
    a.options.x_scale = 1;
    a.options.x_label = with_unit(a.varied, unit);
  }
  const std::vector<double> k =
      sweep.has(a.columns.k_coh) && a.over_k_coh ? sweep.numbers(a.columns.k_coh) : std::vector<double>();
  const std::size_t rows = sweep.rows.size();
  for (std::size_t r = 0; r < rows; ++r) {
    if (a.over_k_coh) {
      a.run_labels.push_back(r < k.size() ? k_coh_label(k[r]) : std::string());
    } else {
      const std::string value = keys[r].substr(keys[r].find('=') + 1);
      a.run_labels.push_back(a.varied + " = " + value + (unit.empty() ? "" : " " + unit));
    }
  }
  return a;
}

std::string k_coh_label(double k_coh) {
  return "k_coh = " + detail::format_number(k_coh, 3) + " N/m";
}

}  // namespace polygran::vis
