// trailercert::models — vehicle geometry, kinematic models, equilibria, error models, Jacobians
// and simulation.  This header is the module's manual; include it to get everything.
//
//   vehicle.hpp      VehicleGeometry and its YAML file (load_vehicle, validation rules)
//   kinematics.hpp   bicycle (2.11), general n-trailer (2.14)-(2.17), truck-dolly-trailer (2.20),
//                    time and spatial forms, domain of definition (2.21)
//   equilibrium.hpp  circular equilibria for constant curvature and their curvature limits
//   path_error.hpp   Frenet-frame path-following error model (4.33)-(4.36), bicycle (4.41),
//                    trajectory tracking (4.25)
//   jacobian.hpp     exact (A, B) by autodiff of the same templated code
//   dual.hpp         forward-mode dual numbers over any scalar (interval Jacobians)
//   parameter_set.hpp  the set of nominal paths a certificate covers, p -> nominal -> (A, B)
//   interval.hpp     interval arithmetic with outward rounding (the third scalar type)
//   simulate.hpp     RK4 and Dormand-Prince 5(4) with a domain-of-definition event
//   input_error.hpp  InputError: the message for bad input (CLI exit code 2)
//
// All models are templated on the scalar type T and share one source of truth: the recursion
// (2.14) in propagate_axles.  Units are SI (metres, radians, 1/m); spatial-form derivatives are
// per metre driven by the truck's rear axle with direction d = +1 (forward) or -1 (backward).
#pragma once

#include "trailercert/models/dual.hpp"
#include "trailercert/models/equilibrium.hpp"
#include "trailercert/models/input_error.hpp"
#include "trailercert/models/interval.hpp"
#include "trailercert/models/jacobian.hpp"
#include "trailercert/models/kinematics.hpp"
#include "trailercert/models/parameter_set.hpp"
#include "trailercert/models/path_error.hpp"
#include "trailercert/models/simulate.hpp"
#include "trailercert/models/vehicle.hpp"
