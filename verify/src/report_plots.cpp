#include "report_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "uchosma/report/gnuplot.hpp"

namespace uchosma::verifier::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) { return gnuplot_number(v); }

std::string file_stem(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  return out;
}

std::string terminal(const std::string& output, int w, int h) {
  return fmt::format("set terminal svg size {},{} dynamic noenhanced font 'sans,12'\nset output {}\n"
                     "set datafile missing 'NaN'\n",
                     w, h, gnuplot_quote(output));
}

std::string vec_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::format("{:.4g}", v[i]);
  return s + "]";
}

}  // namespace

std::vector<std::string> coordinate_names(const Problem& problem, std::size_t n) {
  std::vector<std::string> names;
  if (problem.plant && problem.plant->physical_initial_conditions()) {
    names = problem.plant->state_names();  // initial conditions over the physical state
  } else if (problem.plant) {
    const auto loops = problem.plant->loops();
    for (const auto& l : loops)
      for (int i = 1; i <= l.order; ++i)
        names.push_back(loops.size() > 1 ? fmt::format("{}_e{}", l.name, i) : fmt::format("e{}", i));
  }
  if (names.size() != n) {
    names.clear();
    for (std::size_t i = 1; i <= n; ++i) names.push_back(fmt::format("e{}", i));
  }
  return names;
}

std::vector<Plot> heatmap_plots(const WorstCase& wc, const std::vector<std::string>& names,
                                std::string* why_none) {
  std::vector<Plot> plots;
  const std::vector<int>& shape = wc.grid_shape;
  const std::size_t n = shape.size();
  if (n == 0 || wc.grid.empty()) {
    *why_none = "the scenario has no initial-condition grid (ic_box/grid), so there is no map";
    return plots;
  }
  std::size_t cells = 1;
  for (int s : shape) cells *= static_cast<std::size_t>(std::max(s, 0));
  if (cells != wc.grid.size() || names.size() != n) {
    *why_none = fmt::format("the grid has {} cases but grid_shape {} implies {}: no map drawn",
                            wc.grid.size(), fmt::join(shape, "×"), cells);
    return plots;
  }
  for (const auto& c : wc.grid) {
    if (c.ic.size() != n) {
      *why_none = "a grid case has an initial condition of the wrong length: no map drawn";
      return plots;
    }
  }
  // Row-major, last coordinate fastest.
  std::vector<std::size_t> stride(n, 1);
  for (std::size_t i = n - 1; i > 0; --i) stride[i - 1] = stride[i] * static_cast<std::size_t>(shape[i]);
  auto flat = [&](const std::vector<int>& idx) {
    std::size_t f = 0;
    for (std::size_t i = 0; i < n; ++i) f += stride[i] * static_cast<std::size_t>(idx[i]);
    return f;
  };
  // Axis values and half cell widths.
  std::vector<std::vector<double>> axis(n);
  std::vector<double> half(n, 0.5);
  for (std::size_t i = 0; i < n; ++i) {
    for (int j = 0; j < shape[i]; ++j) axis[i].push_back(wc.grid[stride[i] * static_cast<std::size_t>(j)].ic[i]);
    if (shape[i] > 1) {
      const auto [lo, hi] = std::minmax_element(axis[i].begin(), axis[i].end());
      const double w = (*hi - *lo) / (shape[i] - 1);
      half[i] = w > 0 ? w / 2 : 0.5;
    } else {
      half[i] = std::max(0.5, 0.1 * std::abs(axis[i][0]));
    }
  }
  // The reference cell of the slices: nearest to the worst case, else the worst grid cell.
  std::vector<int> ref(n, 0);
  if (wc.worst.ic.size() == n) {
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < shape[i]; ++j) {
        const double d = std::abs(axis[i][static_cast<std::size_t>(j)] - wc.worst.ic[i]);
        if (d < best) best = d, ref[i] = j;
      }
    }
  } else {
    std::size_t w = 0;
    for (std::size_t k = 1; k < wc.grid.size(); ++k)
      if (worse_outcome(wc.grid[k].result, wc.grid[w].result)) w = k;
    for (std::size_t i = 0; i < n; ++i) ref[i] = static_cast<int>((w / stride[i]) % static_cast<std::size_t>(shape[i]));
  }

  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (n == 1) {
    pairs.push_back({0, 0});
  } else if (n * (n - 1) / 2 <= 10) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) pairs.push_back({a, b});
  } else {
    for (std::size_t a = 0; a + 1 < n; ++a) pairs.push_back({a, a + 1});
  }

  for (const auto& [a, b] : pairs) {
    const bool one_d = n == 1;
    Plot p;
    p.name = one_d ? "heatmap_" + file_stem(names[0]) : "heatmap_" + file_stem(names[a]) + "_" + file_stem(names[b]);
    std::string fixed;
    for (std::size_t i = 0; i < n; ++i) {
      if (i == a || i == b) continue;
      fixed += (fixed.empty() ? "" : ", ") + fmt::format("{} = {:.4g}", names[i], axis[i][static_cast<std::size_t>(ref[i])]);
    }
    std::ostringstream d;
    d << "# settling-time map over (" << names[a] << ", " << (one_d ? "-" : names[b]) << ")"
      << (fixed.empty() ? std::string() : "; fixed: " + fixed) << "\n";
    d << "# columns: " << names[a] << " " << (one_d ? "y" : names[b])
      << " half_width_x half_width_y settling_time status\n";
    int settled = 0, unsettled = 0;
    double tmax_settled = 0.0;
    const int na = shape[a], nb = one_d ? 1 : shape[b];
    for (int ja = 0; ja < na; ++ja) {
      for (int jb = 0; jb < nb; ++jb) {
        std::vector<int> idx = ref;
        idx[a] = ja;
        if (!one_d) idx[b] = jb;
        const CaseResult& c = wc.grid[flat(idx)];
        const bool ok = c.result.status == SimStatus::settled && c.result.settling_time.has_value();
        const double ts = ok ? *c.result.settling_time : kNaN;
        if (ok) ++settled, tmax_settled = std::max(tmax_settled, ts);
        else ++unsettled;
        d << g(c.ic[a]) << ' ' << (one_d ? "0" : g(c.ic[b])) << ' ' << g(half[a]) << ' '
          << (one_d ? "0.5" : g(half[b])) << ' ' << g(ts) << ' ' << to_string(c.result.status) << '\n';
      }
    }
    p.data = d.str();
    const double xlo = *std::min_element(axis[a].begin(), axis[a].end()) - half[a];
    const double xhi = *std::max_element(axis[a].begin(), axis[a].end()) + half[a];
    const double ylo = one_d ? -0.5 : *std::min_element(axis[b].begin(), axis[b].end()) - half[b];
    const double yhi = one_d ? 0.5 : *std::max_element(axis[b].begin(), axis[b].end()) + half[b];
    std::ostringstream s;
    s << terminal(p.name + ".svg", 800, 600);
    const std::string title =
        one_d ? "settling time over " + names[a]
              : "settling time over (" + names[a] + ", " + names[b] + ")" + (fixed.empty() ? "" : " at " + fixed);
    s << "set title " << gnuplot_quote(title) << "\n";
    s << "set xlabel " << gnuplot_quote(names[a]) << "\n";
    if (one_d) s << "unset ytics\n";
    else s << "set ylabel " << gnuplot_quote(names[b]) << "\n";
    s << "set xrange [" << g(xlo) << ":" << g(xhi) << "]\nset yrange [" << g(ylo) << ":" << g(yhi) << "]\n";
    s << "set cblabel 'settling time [s]'\n";
    s << "set palette defined (0 '#fde725', 0.33 '#5ec962', 0.66 '#3b528b', 1 '#440154')\n";
    s << "set cbrange [0:" << g(tmax_settled > 0 ? tmax_settled : 1.0) << "]\n";
    s << "set key outside below horizontal\nset tics out\n";
    const std::string file = gnuplot_quote(p.name + ".dat");
    std::vector<std::string> series;
    if (settled > 0)
      series.push_back(file + " using 1:2:3:4:(strcol(6) eq 'settled' ? $5 : NaN) with boxxyerror "
                              "fs solid 1.0 border lc rgb 'white' lc palette title 'settled (colour: settling time)'");
    if (unsettled > 0)
      series.push_back(file + " using 1:(strcol(6) eq 'settled' ? NaN : $2):3:4 with boxxyerror "
                              "fs pattern 2 border lc rgb '#d00000' lc rgb '#d00000' "
                              "title 'not settled (not_settled, diverged, work_limit or singular_input)'");
    if (wc.worst.ic.size() == n) {
      const double wx = wc.worst.ic[a], wy = one_d ? 0.0 : wc.worst.ic[b];
      if (wx >= xlo && wx <= xhi && wy >= ylo && wy <= yhi) {
        s << "$worst << EOD\n" << g(wx) << ' ' << g(wy) << "\nEOD\n";
        series.push_back("$worst using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb 'black' title 'worst case'");
      }
    }
    s << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i) s << (i ? ", \\\n     " : "") << series[i];
    s << "\nset output\n";
    p.script = s.str();
    p.caption = fmt::format(
        "Settling time over the {} grid{}: {} of {} cells shown, {} settled, {} not settled "
        "(hatched red){}.",
        fmt::join(shape, "×"),
        n > 2 ? " (2-D slice through the cell nearest to the worst case; " + fixed + ")" : "",
        na * nb, cells, settled, unsettled,
        wc.worst.ic.size() == n ? ", worst case " + vec_text(wc.worst.ic) + " marked" : "");
    plots.push_back(std::move(p));
  }
  return plots;
}

Plot uniformity_plot(const UniformityStudy& u, const std::vector<std::pair<std::string, double>>& tmax,
                     double horizon, const Comparison* comparison) {
  Plot p;
  p.name = "uniformity";
  if (u.radii.empty()) return Plot{};
  // The comparison rows drawn beside the verified study: every row with a study of its own (the
  // row of the verified controllers is the verified study itself, drawn in black).
  std::vector<const ComparisonRow*> rows;
  std::string verified_label;
  if (comparison != nullptr) {
    for (const ComparisonRow& row : comparison->rows) {
      if (!row.uniformity || row.uniformity->radii.empty()) continue;
      if (row.reused) verified_label = row.label;
      else rows.push_back(&row);
    }
  }
  // Radii: the union of every study's (all are 10^k from the same k, so equal values compare equal).
  std::vector<double> radii = u.radii;
  for (const ComparisonRow* row : rows) radii.insert(radii.end(), row->uniformity->radii.begin(), row->uniformity->radii.end());
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  auto at = [](const std::vector<double>& rs, const std::vector<double>& values, double R) {
    const auto it = std::find(rs.begin(), rs.end(), R);
    const auto i = static_cast<std::size_t>(it - rs.begin());
    return it != rs.end() && i < values.size() ? values[i] : kNaN;
  };
  const std::size_t nd = u.directions.size();
  std::ostringstream d;
  d << "# T(R): radius, worst over directions (NaN: not settled), marker at the horizon where the "
       "worst is not settled, then each direction";
  if (!rows.empty()) d << ", then each comparison row's worst and marker";
  d << "\n# R worst unsettled_marker";
  for (const auto& name : u.directions) d << " " << file_stem(name);
  for (const ComparisonRow* row : rows) d << " " << file_stem(row->label) << "_worst " << file_stem(row->label) << "_unsettled";
  d << "\n";
  double ymax = 0.0;
  bool any_unsettled = false, any_worst = false;
  std::vector<bool> dir_any(nd, false);
  std::vector<bool> row_any(rows.size(), false), row_unsettled(rows.size(), false);
  auto unsettled_at = [](const std::vector<double>& rs, double w, double R) {
    return std::find(rs.begin(), rs.end(), R) != rs.end() && !std::isfinite(w);
  };
  for (const double R : radii) {
    const double w = at(u.radii, u.worst, R);
    const bool unsettled = unsettled_at(u.radii, w, R);
    any_unsettled |= unsettled;
    any_worst |= std::isfinite(w);
    if (std::isfinite(w)) ymax = std::max(ymax, w);
    d << g(R) << ' ' << g(w) << ' ' << g(unsettled ? horizon : kNaN);
    for (std::size_t k = 0; k < nd; ++k) {
      const double t = k < u.times.size() ? at(u.radii, u.times[k], R) : kNaN;
      if (std::isfinite(t)) dir_any[k] = true, ymax = std::max(ymax, t);
      d << ' ' << g(t);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const UniformityStudy& s = *rows[i]->uniformity;
      const double t = at(s.radii, s.worst, R);
      const bool off = unsettled_at(s.radii, t, R);
      if (std::isfinite(t)) row_any[i] = true, ymax = std::max(ymax, t);
      row_unsettled[i] = row_unsettled[i] || off;
      d << ' ' << g(t) << ' ' << g(off ? horizon : kNaN);
    }
    d << '\n';
  }
  if (any_unsettled || std::find(row_unsettled.begin(), row_unsettled.end(), true) != row_unsettled.end())
    ymax = std::max(ymax, horizon);
  for (const auto& [loop, t] : tmax)
    if (std::isfinite(t)) ymax = std::max(ymax, t);
  if (!(ymax > 0)) ymax = 1.0;
  // A log axis when the times (and T_max) span more than a factor 20, so neither hides the other.
  double ymin = ymax;
  auto lower = [&ymin](double v) {
    if (std::isfinite(v) && v > 0) ymin = std::min(ymin, v);
  };
  for (double w : u.worst) lower(w);
  for (const auto& row : u.times)
    for (double t : row) lower(t);
  for (const ComparisonRow* row : rows)
    for (double t : row->uniformity->worst) lower(t);
  for (const auto& [loop, t] : tmax) lower(t);
  const bool log_y = ymax / ymin > 20.0;
  p.data = d.str();
  const double xlo = radii.front() / 3.0, xhi = radii.back() * 3.0;
  std::ostringstream s;
  s << terminal("uniformity.svg", 900, 680);
  s << "set title " << gnuplot_quote("settling time T(R) against the initial-condition radius R (verdict: " + std::string(to_string(u.verdict)) + ")") << "\n";
  s << "set logscale x\nset format x '1e%L'\nset xlabel 'R (radius of the initial condition)'\n"
       "set ylabel 'settling time [s]'\nset grid\nset key outside below maxcols 2 Left reverse\n";
  s << "set xrange [" << g(xlo) << ":" << g(xhi) << "]\nset samples 200\n";
  if (log_y) s << "set logscale y\nset yrange [" << g(ymin / 1.5) << ":" << g(ymax * 1.5) << "]\n";
  else s << "set yrange [0:" << g(1.15 * ymax) << "]\n";
  std::vector<std::string> series;
  const std::string file = gnuplot_quote("uniformity.dat");
  for (std::size_t k = 0; k < nd; ++k) {
    if (!dir_any[k]) continue;
    series.push_back(fmt::format("{} using 1:{} with linespoints lw 1 dt 2 pt {} title {}", file, 4 + k,
                                 4 + static_cast<int>(k % 8), gnuplot_quote(u.directions[k])));
  }
  if (any_worst)
    series.push_back(file + " using 1:2 with linespoints lw 3 pt 7 lc rgb 'black' title " +
                     gnuplot_quote(verified_label.empty()
                                       ? std::string("worst over directions")
                                       : "worst over directions: " + verified_label + " (" + std::string(to_string(u.verdict)) + ")"));
  if (any_unsettled)
    series.push_back(file + " using 1:3 with points pt 2 ps 2 lw 2 lc rgb '#d00000' title " +
                     gnuplot_quote(fmt::format("not settled (drawn at the horizon, {:.4g} s)", horizon)));
  static const char* const kRowColours[] = {"#e377c2", "#bcbd22", "#7f7f7f", "#d62728", "#1f77b4", "#ff7f0e"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const char* colour = kRowColours[i % 6];
    const std::size_t col = 4 + nd + 2 * i;
    const std::string& label = rows[i]->label;
    if (row_any[i])
      series.push_back(fmt::format("{} using 1:{} with linespoints lw 3 pt {} lc rgb '{}' title {}", file, col,
                                   5 + static_cast<int>(2 * i % 8), colour,
                                   gnuplot_quote("worst over directions: " + label + " (" +
                                                 std::string(to_string(rows[i]->uniformity->verdict)) + ")")));
    if (row_unsettled[i])
      series.push_back(fmt::format("{} using 1:{} with points pt 2 ps 2 lw 2 lc rgb '{}' title {}", file, col + 1,
                                   colour, gnuplot_quote(label + ": not settled (drawn at the horizon)")));
  }
  static const char* const kTmaxColours[] = {"#1f77b4", "#9467bd", "#8c564b", "#17becf"};
  std::size_t loop_index = 0;
  for (const auto& [loop, t] : tmax) {
    const char* colour = kTmaxColours[loop_index++ % 4];
    if (!std::isfinite(t)) continue;
    series.push_back(fmt::format("{} with lines lw 2 dt 3 lc rgb '{}' title {}", g(t), colour,
                                 gnuplot_quote(fmt::format("T_max of Lemma 1 ({}) = {:.4g} s", loop, t))));
  }
  const bool have_log = std::isfinite(u.log_a) && std::isfinite(u.log_b) && (u.log_a != 0.0 || u.log_b != 0.0);
  const bool have_pow = std::isfinite(u.pow_a) && std::isfinite(u.pow_c) && std::isfinite(u.pow_p) &&
                        (u.pow_a != 0.0 || u.pow_c != 0.0);
  if (have_log)
    series.push_back(fmt::format("{} + {}*log10(x) with lines lw 1.5 lc rgb '#2ca02c' title {}", g(u.log_a),
                                 g(u.log_b),
                                 gnuplot_quote(fmt::format("fit {:.4g} + {:.4g} log10 R", u.log_a, u.log_b))));
  if (have_pow)
    series.push_back(fmt::format("{} + {}*x**({}) with lines lw 1.5 lc rgb '#ff7f0e' title {}", g(u.pow_a),
                                 g(u.pow_c), g(u.pow_p),
                                 gnuplot_quote(fmt::format("fit {:.4g} + {:.4g} R^{:.4g}", u.pow_a, u.pow_c, u.pow_p))));
  if (series.empty()) series.push_back("NaN notitle");
  s << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) s << (i ? ", \\\n     " : "") << series[i];
  s << "\nset output\n";
  p.script = s.str();
  std::string others;
  for (const ComparisonRow* row : rows)
    others += (others.empty() ? "" : ", ") + row->label + " " + std::string(to_string(row->uniformity->verdict));
  const auto [rlo, rhi] = std::minmax_element(u.radii.begin(), u.radii.end());
  p.caption = "T(R) for R = " + fmt::format("{:.3g} … {:.3g}", *rlo, *rhi) +
              " along each direction (dashed) and the worst over directions (black" +
              (verified_label.empty() ? "" : ", " + verified_label) +
              "), Lemma 1's T_max (dotted, a bound on the σ-subsystem only), the fitted laws; verdict: " + std::string(to_string(u.verdict)) +
              (u.law.empty() ? "" : " (" + u.law + ")") +
              (others.empty() ? "" : ". The other comparison rows' worst T(R) in colour (the same radii and directions): " + others) +
              ".";
  return p;
}

Plot comparison_plot(const Comparison& c, const std::vector<std::string>& names) {
  std::vector<const ComparisonRow*> rows;
  for (const auto& r : c.rows)
    if (!r.trajectory.t.empty() && r.trajectory.e.size() == r.trajectory.t.size()) rows.push_back(&r);
  if (rows.empty()) return Plot{};
  Plot p;
  p.name = "comparison";
  const std::size_t ne = rows.front()->trajectory.e.front().size();
  const std::size_t nu = rows.front()->trajectory.u.empty() ? 0 : rows.front()->trajectory.u.front().size();
  auto name_of = [&](std::size_t i) { return i < names.size() ? names[i] : fmt::format("e{}", i + 1); };
  std::ostringstream d;
  d << "# comparison from the initial condition " << vec_text(c.figure_ic)
    << ": one block per controller (gnuplot index), separated by two blank lines\n# t";
  for (std::size_t i = 0; i < ne; ++i) d << ' ' << file_stem(name_of(i));
  for (std::size_t j = 0; j < nu; ++j) d << " u" << j + 1;
  d << '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Trajectory& tr = rows[r]->trajectory;
    d << "# block " << r << ": " << rows[r]->label << '\n';
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      d << g(tr.t[k]);
      for (std::size_t i = 0; i < ne; ++i) d << ' ' << g(i < tr.e[k].size() ? tr.e[k][i] : kNaN);
      for (std::size_t j = 0; j < nu; ++j) d << ' ' << g(k < tr.u.size() && j < tr.u[k].size() ? tr.u[k][j] : kNaN);
      d << '\n';
    }
    d << "\n\n";
  }
  p.data = d.str();
  const std::string file = gnuplot_quote("comparison.dat");
  const std::size_t panels = ne + nu;
  std::ostringstream s;
  s << terminal("comparison.svg", 900, static_cast<int>(std::min<std::size_t>(panels, 8) * 260 + 40));
  s << "set grid\nset key inside top right opaque box\nset xlabel 't [s]'\nset lmargin 12\nset rmargin 4\n";
  s << "set multiplot layout " << panels << ",1 title "
    << gnuplot_quote("compared controllers from " + vec_text(c.figure_ic)) << "\n";
  auto panel = [&](const std::string& title, std::size_t col) {
    s << "set title " << gnuplot_quote(title) << "\nplot ";
    for (std::size_t r = 0; r < rows.size(); ++r)
      s << (r ? ", " : "") << file << " index " << r << " using 1:" << col << " with lines lw 1.3 title "
        << gnuplot_quote(rows[r]->label);
    s << "\n";
  };
  for (std::size_t i = 0; i < ne; ++i) panel("state " + name_of(i), 2 + i);
  for (std::size_t j = 0; j < nu; ++j) panel(fmt::format("control u{}", j + 1), 2 + ne + j);
  s << "unset multiplot\nset output\n";
  p.script = s.str();
  p.caption = "States (chain coordinates) and control of the compared controllers from the initial condition " +
              vec_text(c.figure_ic) + ", one line per controller (the paper's Figs. 1–3 show the same for Sec. 4.1).";
  return p;
}

Plot trajectory_plot(const WorstCase& wc, const std::vector<std::string>& names, double eps) {
  const Trajectory& tr = wc.worst_trajectory;
  if (tr.t.empty() || tr.e.size() != tr.t.size()) return Plot{};
  Plot p;
  p.name = "worst_trajectory";
  const std::size_t ne = tr.e.front().size();
  const std::size_t nu = tr.u.size() == tr.t.size() && !tr.u.empty() ? tr.u.front().size() : 0;
  std::ostringstream d;
  d << "# worst case: t, chain coordinates, actuator inputs, max_i |e_i|\n# t";
  for (std::size_t i = 0; i < ne; ++i) d << ' ' << (i < names.size() ? file_stem(names[i]) : fmt::format("e{}", i + 1));
  for (std::size_t j = 0; j < nu; ++j) d << " u" << j + 1;
  d << " max_abs_e\n";
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    d << g(tr.t[k]);
    double m = 0.0;
    for (std::size_t i = 0; i < ne; ++i) {
      const double v = i < tr.e[k].size() ? tr.e[k][i] : kNaN;
      d << ' ' << g(v);
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
    for (std::size_t j = 0; j < nu; ++j) d << ' ' << g(j < tr.u[k].size() ? tr.u[k][j] : kNaN);
    d << ' ' << g(m > 0 ? m : kNaN) << '\n';
  }
  p.data = d.str();
  const std::string file = gnuplot_quote("worst_trajectory.dat");
  const auto& r = wc.worst.result;
  const bool settled = r.status == SimStatus::settled && r.settling_time.has_value();
  std::ostringstream s;
  s << terminal("worst_trajectory.svg", 900, nu > 0 ? 900 : 640);
  s << "set grid\nset key inside top right opaque box\nset xlabel 't [s]'\nset lmargin 11\nset rmargin 4\n";
  s << "set multiplot layout " << (nu > 0 ? 3 : 2) << ",1 title "
    << gnuplot_quote("worst case from " + vec_text(wc.worst.ic) + ": " +
                     (settled ? fmt::format("settled at {:.4g} s", *r.settling_time)
                              : std::string("not settled (") + std::string(to_string(r.status)) + ")"))
    << "\n";
  if (settled) s << "set arrow 1 from " << g(*r.settling_time) << ", graph 0 to " << g(*r.settling_time)
                 << ", graph 1 nohead dt 3 lc rgb '#d00000'\n";
  s << "set title 'states (chain coordinates)'\nplot ";
  for (std::size_t i = 0; i < ne; ++i)
    s << (i ? ", " : "") << file << " using 1:" << 2 + i << " with lines lw 1.5 title "
      << gnuplot_quote(i < names.size() ? names[i] : fmt::format("e{}", i + 1));
  s << "\n";
  if (nu > 0) {
    s << "set title 'control'\nplot ";
    for (std::size_t j = 0; j < nu; ++j)
      s << (j ? ", " : "") << file << " using 1:" << 2 + ne + j << " with lines lw 1 title 'u" << j + 1 << "'";
    s << "\n";
  }
  s << "set title 'max_i |e_i| against the settling ball'\nset logscale y\nset format y '1e%L'\nset yrange ["
    << g(eps / 10) << ":*]\nplot "
    << file << " using 1:" << 2 + ne + nu << " with lines lw 1.5 lc rgb 'black' title 'max |e_i|', "
    << g(eps) << " with lines dt 2 lc rgb '#d00000' title " << gnuplot_quote(fmt::format("epsilon = {:.3g}", eps)) << "\n";
  s << "unset multiplot\nset output\n";
  p.script = s.str();
  p.caption = "The worst case's trajectory: chain coordinates, control" +
              std::string(" and max_i |e_i| on a log axis against ε") +
              (settled ? fmt::format("; the dotted line marks the settling time {:.4g} s", *r.settling_time)
                       : std::string("; it did not settle")) + ".";
  return p;
}

void render(Plot& plot) {
  GnuplotJob job;
  job.name = plot.name;
  job.script = plot.script;
  job.data.emplace_back(plot.name + ".dat", plot.data);
  job.output = plot.name + ".svg";
  plot.svg = run_gnuplot(job);
}

}  // namespace uchosma::verifier::report
