// widgets::FrequencyAmplitudePlot (figures 3.10/3.11, 5.1): hand-made rows whose drawing is known.
#include <gtest/gtest.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_scale_div.h>

#include <QImage>
#include <filesystem>

#include "widgets/figure_export.hpp"
#include "widgets/frequency_amplitude_plot.hpp"

using namespace ambstudio;

namespace {

template <class Item>
std::vector<Item*> items_of(QwtPlot* p, int rtti) {
  std::vector<Item*> out;
  for (QwtPlotItem* i : p->itemList(rtti)) out.push_back(static_cast<Item*>(i));
  return out;
}

const std::vector<fagraph::BoundaryRow> kRows = {{20e-6, 250.0, 500.0, std::nullopt, 600},
                                                 {100e-6, 50.0, std::nullopt, 400.0, 400}};

}  // namespace

// Reference: the rows themselves. Amplitudes in µm on the horizontal axis, boundaries in Hz; a boundary not
// reached has no point; the region below it reaches the next boundary reached or the row's end.
TEST(FrequencyAmplitudePlot, DrawsTheBoundariesAndRegionsOfTheRows) {
  widgets::FrequencyAmplitudePlot plot("m");
  plot.set_rows(kRows);
  const auto curves = items_of<QwtPlotCurve>(plot.plot(), QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(curves.size(), 3u);  // f_ab, f_bc, f_d
  EXPECT_EQ(curves[0]->dataSize(), 2u);
  EXPECT_EQ(curves[1]->dataSize(), 1u);
  EXPECT_EQ(curves[2]->dataSize(), 1u);
  EXPECT_DOUBLE_EQ(curves[0]->sample(1).x(), 100.0);  // µm
  EXPECT_DOUBLE_EQ(curves[0]->sample(1).y(), 50.0);
  const auto regions = items_of<QwtPlotIntervalCurve>(plot.plot(), QwtPlotItem::Rtti_PlotIntervalCurve);
  ASSERT_EQ(regions.size(), 4u);  // A, B, C, D
  // 100 µm: B from 50 Hz to f_d = 400 Hz (C not reached before delevitation), C empty, D from 400 Hz to the top.
  EXPECT_DOUBLE_EQ(regions[1]->sample(1).interval.maxValue(), 400.0);
  EXPECT_DOUBLE_EQ(regions[2]->sample(1).interval.width(), 0.0);
  EXPECT_DOUBLE_EQ(regions[3]->sample(1).interval.minValue(), 400.0);
  EXPECT_DOUBLE_EQ(regions[3]->sample(1).interval.maxValue(), 600.0);
  // 20 µm: no delevitation seen, so no region D.
  EXPECT_DOUBLE_EQ(regions[3]->sample(0).interval.width(), 0.0);
  plot.plot()->replot();
  EXPECT_GE(plot.plot()->axisScaleDiv(QwtPlot::yLeft).upperBound(), 600.0);
}

TEST(FrequencyAmplitudePlot, OverlaysASpectrumAndExports) {
  widgets::FrequencyAmplitudePlot plot("A");
  plot.set_rows(kRows);
  EXPECT_DOUBLE_EQ(plot.amplitude_scale(), 1e3);
  plot.set_excitation_spectrum({0, 10, 20}, {1e-5, 3e-5, 2e-5}, 5e-5);
  const auto curves = items_of<QwtPlotCurve>(plot.plot(), QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(curves.size(), 4u);
  EXPECT_EQ(curves[3]->dataSize(), 2u);  // DC left out
  EXPECT_DOUBLE_EQ(curves[3]->sample(0).x(), 3e-2);  // mA
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "fagraph_plot_test.png";
  widgets::export_figure({plot.plot()}, out.string(), {600, 400, 100});
  EXPECT_FALSE(QImage(QString::fromStdString(out.string())).isNull());
  std::filesystem::remove(out);
}
