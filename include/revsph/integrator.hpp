// Symmetric compositions of the leapfrog step (Yoshida 1990; Kahan & Li
// 1997, as in the JANUS integrator): a step is leapfrog substeps of
// gamma_i dt with gamma symmetric, so flip-step-flip still undoes a step
// bit for bit on the lattice. Adjacent half kicks are merged into one kick,
// and the last kick of a step is the first of the next, so a step costs as
// many force evaluations as it has substeps.
#pragma once

#include <string>
#include <vector>

namespace revsph {

enum class IntegratorType { leapfrog, yoshida4, kahan_li6 };

bool parse_integrator(const std::string& text, IntegratorType& type);
std::string integrator_name(IntegratorType type);
int integrator_order(IntegratorType type);

// gamma_i: the substep lengths in units of dt (they sum to 1).
std::vector<double> substeps(IntegratorType type);

// The kick scales in units of dt: kick[0] = gamma_0 / 2 before the first
// drift, kick[i] = (gamma_{i-1} + gamma_i) / 2 between drifts, and
// kick[s] = gamma_{s-1} / 2 after the last (equal to kick[0]).
std::vector<double> kick_scales(IntegratorType type);

// The largest Courant number dt c / R every run of bench/stability_map/stability_map.sh
// survived with this integrator (dam_break_coarse and perturbed_box, three
// and two resolutions, Wendland C2 R = 3 and 4 dr, cubic spline): leapfrog
// 0.5, yoshida4 0.4 (its -1.70 dt substep), kahan_li6 0.7. docs/status.md.
double stable_courant(IntegratorType type);

} // namespace revsph
