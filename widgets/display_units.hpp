#pragma once
// How a signal in SI units is shown: the quantity's name, the display unit and the factor from SI to it
// (DESIGN.md: SI inside the engine and in files; plots may show µm, mm/s, …). Figures and GUI plots take
// their axis labels and scales from a record's units through this one table.
#include <QString>
#include <string>

namespace ambstudio::widgets {

struct DisplayScale {
  QString quantity;    ///< "Position", "Current", … ("Value" for an unknown unit)
  QString unit;        ///< as shown: "µm", "A", … (empty: no unit known)
  double factor = 1;   ///< display value = factor × SI value

  /// "Position [µm]", or the quantity alone when no unit is known.
  QString axis_label() const { return unit.isEmpty() ? quantity : quantity + " [" + unit + "]"; }
};

/// The display of SI unit `si_unit` (as io::TimeSeries::units has it: "m", "m/s", "A", "V", "N", "T",
/// "1", …; "" = not known). Units not in the table are shown as they are, factor 1.
DisplayScale display_scale_of(const std::string& si_unit);

}  // namespace ambstudio::widgets
