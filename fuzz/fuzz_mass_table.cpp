// libFuzzer target: the mass-profile table (plant::TableMassProfile::FromCsvText) and the
// profile it builds, queried at and between its breakpoints. Bad input must end in InputError
// or ConfigError; a crash, another exception or undefined behaviour is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/plant/mass_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace smclab;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::unique_ptr<plant::TableMassProfile> p;
  try {
    p = plant::TableMassProfile::FromCsvText(text, "fuzz.csv");
  } catch (const core::InputError&) {
    return 0;
  } catch (const core::ConfigError&) {
    return 0;
  }
  // A table that was accepted gives finite, positive masses everywhere.
  const double lo = p->MinMass();
  if (!(lo > 0.0) || !std::isfinite(lo)) std::abort();
  // Simulated time starts at 0; each t is queried with the piece that holds it. (With t < 0 a
  // row at t = 0 is extrapolated backwards, to a mass of 0 for the input kept in the corpus as
  // regression-extrapolation-before-t0.csv: outside the domain, so not queried.)
  std::vector<double> ts = {0.0, 1e9};
  for (double b : p->breakpoints()) {
    ts.push_back(b);
    ts.push_back(std::nextafter(b, -INFINITY));
  }
  for (double t : ts) {
    const plant::Masses m = p->At(t, p->PieceAt(t));
    if (!(m.m1 > 0.0) || !(m.m2 > 0.0) || !std::isfinite(m.m1) || !std::isfinite(m.m2)) {
      std::abort();
    }
  }
  (void)p->Describe();
  return 0;
}
