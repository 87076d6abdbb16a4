// A case's system, mesh, initial state and model, built as `cablefit simulate` builds them,
// for tests that evaluate the model at its initial state or integrate it themselves.
#pragma once

#include "src/cable_model.h"
#include "src/cable_system.h"
#include "src/initial_state.h"
#include "src/spectral_mesh.h"

namespace cablefit::testing {

struct ModelUnderTest {
  CableSystem sys;
  SpectralMesh col;
  InitialState init;
  CableModel<double> model;
  explicit ModelUnderTest(const CaseSpec& spec)
      : sys(MakeCableSystem(spec)), col(MakeSpectralMesh(spec.numerics)),
        init(MakeInitialState(spec, sys, col)), model(sys, sys.coefficients, col, init.lambda0) {}

  // The model's workspace at t = 0 in the initial state.
  const CableWorkspace<double>& AtRest() {
    rates_.resize(model.Size());
    return model.Evaluate(0.0, init.y.data(), rates_.data());
  }

 private:
  VectorX<double> rates_;
};

}  // namespace cablefit::testing
