// SVG plots for the bench reports (issue 14): power-law fits on log-log axes (bench --scale) and
// the placement of point labels that never overlap (the time-vs-error scatter).
#pragma once

#include <string>
#include <vector>

namespace tt::plot {

// y ~ coefficient * x^exponent by least squares on (log x, log y) over the pairs with x > 0 and
// y > 0; r2 is the coefficient of determination of that fit on the logs (1 - SSres / SStot). Fewer
// than two usable points, all x equal, or all y equal (r2 only): NaN.
struct PowerFit {
  double exponent, coefficient, r2;
  int points = 0;  // pairs used
};
PowerFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y);

// An axis-aligned box in SVG user units, (x, y) its top-left corner. Boxes that only touch do
// not overlap.
struct Box {
  double x = 0, y = 0, w = 0, h = 0;
};
bool overlaps(const Box& a, const Box& b);

// Label geometry: a text of n characters at font size 11 is drawn with textLength = n * kCharW
// (the renderer stretches or squeezes it to exactly that width) and its glyphs lie within
// kLabelH of the box top, the baseline kBaseline below it.
constexpr double kCharW = 6.5, kLabelH = 14.0, kBaseline = 11.0;
double labelWidth(const std::string& text);

// Places one label per anchor point. A label goes to the first of a fixed list of positions
// around its point (its corner rounded to whole units) whose box lies inside `area` and overlaps no
// label placed before it and no marker (a box per point, `markerR` around it); when none is free it
// goes to the next row of a column at x = columnX, rows kLabelH + 2 apart from columnTop (outside
// `area`, drawn with a leader line). So no two label boxes overlap: inside `area` by the check, in
// the column by the rows, and between the two because the column lies outside `area` (columnX >=
// area's right).
struct Placed {
  Box box;
  bool inColumn = false;
};
std::vector<Placed> placeLabels(const std::vector<double>& px, const std::vector<double>& py,
                                const std::vector<double>& widths, const Box& area, double markerR,
                                double columnX, double columnTop);

// One log-log plot: the points of each series, its least-squares line drawn over the series' x
// range, and a legend line "name: ~ N^k, R^2 r (n points)". Non-positive values are left out (the
// legend says how many points were used).
struct Series {
  std::string name;
  std::vector<double> x, y;
};
std::string svgLogLog(const std::string& title, const std::string& xLabel,
                      const std::string& yLabel, const std::vector<Series>& series);

// The colour of series i (a fixed palette, repeating).
const char* seriesColor(size_t i);

}  // namespace tt::plot
