#include "bifctl/aircraft/aircraft_loader.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "bifctl/aircraft/aircraft_build_ups.hpp"
#include "bifctl/aircraft/aircraft_document.hpp"
#include "bifctl/aircraft/mass_properties.hpp"
#include "bifctl/model/expression.hpp"

namespace bifctl {

using namespace aircraft_file;  // NOLINT: the loader uses all of its names

void LoadAircraftDefinition(const std::string& text, const std::string& file,
                            const std::string& base_directory, const AircraftFileOptions& options,
                            AircraftDefinition* d, ModelInfo* info) {
  AircraftDocument doc(text, file);
  BuildUpCompiler compiler(&doc, options, base_directory);
  const toml::table root = doc.Parse();
  const SourceLocation top{doc.file(), 1, 1};
  const AircraftDocument::Fields sections =
      doc.Entries(root, "",
                  {"aircraft", "initial", "mass", "geometry", "environment", "controls", "engine",
                   "variables", "tables", "aerodynamics"});
  auto section = [&](const std::string& name, const std::vector<std::string>& known,
                     bool required) -> std::pair<AircraftDocument::Fields, SourceLocation> {
    const toml::node* node = doc.Find(sections, name);
    if (!node) {
      if (required) doc.Fail(top, fmt::format("[{}]: missing required section", name));
      return {{}, top};
    }
    return {doc.Entries(doc.AsTable(*node, name), name, known), doc.KeyOf(*node)};
  };

  // [aircraft]
  const auto aircraft_section =
      section("aircraft", {"name", "description", "form", "units", "interpolation"}, true);
  const AircraftDocument::Fields& aircraft = aircraft_section.first;
  const SourceLocation& aircraft_at = aircraft_section.second;
  {
    const std::string system =
        doc.String(doc.Required(aircraft, "aircraft", "units", aircraft_at), "aircraft.units");
    auto parsed = UnitSystemFromString(system);
    if (!parsed) {
      doc.Fail(doc.At(*doc.Find(aircraft, "units")),
               fmt::format("aircraft.units: '{}' is not a unit system (english, si){}", system,
                           DidYouMean(system, {"english", "si"})));
    }
    doc.set_units(*parsed);
    d->units = doc.units();
    const std::string file_name = std::filesystem::path(doc.file()).filename().string();
    info->name = doc.Find(aircraft, "name")
                     ? doc.String(*doc.Find(aircraft, "name"), "aircraft.name")
                     : file_name;
    info->description = doc.Find(aircraft, "description")
                            ? doc.String(*doc.Find(aircraft, "description"), "aircraft.description")
                            : "aircraft file";
    if (const toml::node* form = doc.Find(aircraft, "form")) {
      const std::string text = doc.String(*form, "aircraft.form");
      auto parsed_form = AircraftFormFromString(text);
      const std::vector<std::string> forms = {"full", "flight", "longitudinal", "roll_coupling",
                                              "roll_coupling_gravity"};
      if (!parsed_form) {
        doc.Fail(doc.At(*form), fmt::format("aircraft.form: '{}' is not a form{} (known: {})", text,
                                            DidYouMean(text, forms), Join(forms)));
      }
      d->form = *parsed_form;
    }
    if (options.form) d->form = *options.form;
    if (const toml::node* i = doc.Find(aircraft, "interpolation")) {
      const std::string text = doc.String(*i, "aircraft.interpolation");
      auto parsed_interpolation = InterpolationFromString(text);
      if (!parsed_interpolation) {
        doc.Fail(doc.At(*i),
                 fmt::format("aircraft.interpolation: '{}' is not an interpolation (linear, "
                             "spline)",
                             text));
      }
      compiler.set_default_interpolation(*parsed_interpolation);
    }
  }
  const UnitSystem sys = doc.units();
  const Dimension length = Dim(1, 0, 0), speed = Dim(1, 0, -1), angle = Dim(0, 0, 0, 1);
  const Dimension rate = Dim(0, 0, -1, 1), mass_dimension = Dim(0, 1, 0);
  const Dimension inertia = Dim(2, 1, 0), force = Dim(1, 1, -2);

  // [geometry]
  const auto geometry_section =
      section("geometry", {"S", "b", "cbar", "xcg_ref", "description"}, true);
  const AircraftDocument::Fields& geometry = geometry_section.first;
  const SourceLocation& geometry_at = geometry_section.second;
  d->wing_area = doc.Quantity(doc.Required(geometry, "geometry", "S", geometry_at), "geometry.S",
                              Dim(2, 0, 0));
  d->span =
      doc.Quantity(doc.Required(geometry, "geometry", "b", geometry_at), "geometry.b", length);
  d->chord = doc.Quantity(doc.Required(geometry, "geometry", "cbar", geometry_at), "geometry.cbar",
                          length);
  for (const auto& [key, value] :
       {std::pair{"S", d->wing_area}, std::pair{"b", d->span}, std::pair{"cbar", d->chord}}) {
    doc.RequirePositive(*doc.Find(geometry, key), fmt::format("geometry.{}", key), value,
                        "a reference length or area");
  }
  if (const toml::node* ref = doc.Find(geometry, "xcg_ref")) {
    d->reference_cg = doc.Number(*ref, "geometry.xcg_ref");
  }

  // [mass]
  const auto mass_section =
      section("mass", {"mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "xcg"}, true);
  const AircraftDocument::Fields& mass = mass_section.first;
  const SourceLocation& mass_at = mass_section.second;
  auto mass_value = [&](const char* key, const Dimension& dim, bool required) {
    const toml::node* node = doc.Find(mass, key);
    if (!node) {
      if (required) doc.Required(mass, "mass", key, mass_at);
      return 0.0;
    }
    return doc.Quantity(*node, fmt::format("mass.{}", key), dim);
  };
  const double mass_slug = mass_value("mass", mass_dimension, true);
  const double ixx = mass_value("Ixx", inertia, true), iyy = mass_value("Iyy", inertia, true);
  const double izz = mass_value("Izz", inertia, true), ixy = mass_value("Ixy", inertia, false);
  const double ixz = mass_value("Ixz", inertia, false), iyz = mass_value("Iyz", inertia, false);
  doc.RequirePositive(*doc.Find(mass, "mass"), "mass.mass", mass_slug, "the mass of the aircraft");
  {
    const InertiaCheck check =
        CheckInertia(ixx, iyy, izz, ixy, ixz, iyz, SystemUnitText(inertia, sys));
    if (!check.ok) {
      const char* const keys[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
      const toml::node* culprit = doc.Find(mass, keys[check.culprit]);
      doc.Fail(culprit ? doc.At(*culprit) : mass_at, "mass: " + check.why);
    }
  }
  const double xcg = doc.Find(mass, "xcg") ? doc.Number(*doc.Find(mass, "xcg"), "mass.xcg")
                                           : d->reference_cg.value_or(0.0);

  // [environment]
  const auto environment_section = section("environment", {"atmosphere", "gravity"}, true);
  const AircraftDocument::Fields& environment = environment_section.first;
  const SourceLocation& environment_at = environment_section.second;
  {
    const toml::node& a = doc.Required(environment, "environment", "atmosphere", environment_at);
    const std::string text = doc.String(a, "environment.atmosphere");
    if (text == "stevens_lewis") {
      d->atmosphere = AtmosphereModel::kStevensLewis;
    } else if (text == "isa") {
      d->atmosphere = AtmosphereModel::kIsa;
    } else {
      doc.Fail(doc.At(a), fmt::format("environment.atmosphere: '{}' is not an atmosphere{} (known: "
                                      "stevens_lewis, isa)",
                                      text, DidYouMean(text, {"stevens_lewis", "isa"})));
    }
  }
  const double gravity =
      doc.Quantity(doc.Required(environment, "environment", "gravity", environment_at),
                   "environment.gravity", Dim(1, 0, -2));
  if (gravity < 0) {
    doc.Fail(doc.At(*doc.Find(environment, "gravity")),
             fmt::format("environment.gravity: must not be negative, got {}", gravity));
  }

  // [controls]: parameters (and increments d_NAME as inputs).
  const auto controls_section = section("controls", {}, true);
  const AircraftDocument::Fields& controls = controls_section.first;
  const SourceLocation& controls_at = controls_section.second;
  std::vector<Symbol> control_symbols;
  std::vector<Unit> control_units;
  for (const auto& [name, node] : controls) {
    const std::string path = "controls." + name;
    if (!IsIdentifier(name) || IsReservedName(name)) {
      doc.Fail(doc.KeyOf(*node),
               fmt::format("{}: '{}' cannot be a name (identifier, not a function)", path, name));
    }
    const AircraftDocument::Fields fields =
        doc.Entries(doc.AsTable(*node, path), path, {"unit", "value", "description"});
    const Unit unit =
        doc.UnitOf(doc.Required(fields, path, "unit", doc.KeyOf(*node)), path + ".unit");
    Symbol symbol{name, unit.text, "", 0.0};
    if (const toml::node* v = doc.Find(fields, "value"))
      symbol.value = doc.QuantityIn(*v, path + ".value", unit);
    if (const toml::node* t = doc.Find(fields, "description")) {
      symbol.description = doc.String(*t, path + ".description");
    }
    control_symbols.push_back(symbol);
    control_units.push_back(unit);
  }
  if (control_symbols.empty()) doc.Fail(controls_at, "controls: at least one control");
  d->control_count = static_cast<int>(control_symbols.size());

  // The variables the build-ups see.
  auto add_variable = [&](const std::string& name, int index, const Unit& unit) {
    compiler.AddVariable(name, index, unit);
  };
  add_variable("V", kSpeed, SystemUnit(speed, sys));
  add_variable("alpha", kAlpha, SystemUnit(angle, sys));
  add_variable("beta", kBeta, SystemUnit(angle, sys));
  add_variable("phi", kPhi, SystemUnit(angle, sys));
  add_variable("theta", kTheta, SystemUnit(angle, sys));
  add_variable("p", kRollRate, SystemUnit(rate, sys));
  add_variable("q", kPitchRate, SystemUnit(rate, sys));
  add_variable("r", kYawRate, SystemUnit(rate, sys));
  add_variable("altitude", kAltitude, SystemUnit(length, sys));
  add_variable("mach", kMach, SystemUnit({}, sys));
  add_variable("qbar", kDynamicPressure, SystemUnit(Dim(-1, 1, -2), sys));
  add_variable("rho", kDensity, SystemUnit(Dim(-3, 1, 0), sys));
  add_variable("xcg", kXcg, SystemUnit({}, sys));
  add_variable("S", kWingArea, SystemUnit(Dim(2, 0, 0), sys));
  add_variable("b", kSpan, SystemUnit(length, sys));
  add_variable("cbar", kChord, SystemUnit(length, sys));
  add_variable("xcg_ref", kReferenceCg, SystemUnit({}, sys));
  add_variable("g", kGravity, SystemUnit(Dim(1, 0, -2), sys));
  for (int k = 0; k < d->control_count; ++k) {
    if (compiler.HasVariable(control_symbols[k].name)) {
      doc.Fail(doc.KeyOf(*controls[k].second),
               fmt::format("controls.{}: '{}' is already a variable", control_symbols[k].name,
                           control_symbols[k].name));
    }
    add_variable(control_symbols[k].name, kBaseVariableCount + k, control_units[k]);
  }

  // [engine] (the power variable exists with the Stevens & Lewis engine).
  const auto engine_section =
      section("engine",
              {"type", "throttle", "idle", "military", "maximum", "gearing", "thrust",
               "angular_momentum", "thrust_pitch", "thrust_yaw", "nozzle_arm", "description"},
              false);
  const AircraftDocument::Fields& engine = engine_section.first;
  const SourceLocation& engine_at = engine_section.second;
  double engine_momentum = 0, thrust_pitch = 0, thrust_yaw = 0, nozzle_arm = 0;
  if (!engine.empty()) {
    const toml::node& type_node = doc.Required(engine, "engine", "type", engine_at);
    const std::string type = doc.String(type_node, "engine.type");
    const std::vector<std::string> types = {"none", "stevens_lewis", "table"};
    if (type == "none") {
      d->engine = EngineType::kNone;
    } else if (type == "stevens_lewis") {
      d->engine = EngineType::kStevensLewis;
    } else if (type == "table") {
      d->engine = EngineType::kTable;
    } else {
      doc.Fail(doc.At(type_node),
               fmt::format("engine.type: '{}' is not an engine type{} (known: {})", type,
                           DidYouMean(type, types), Join(types)));
    }
    if (const toml::node* h = doc.Find(engine, "angular_momentum")) {
      engine_momentum = doc.Quantity(*h, "engine.angular_momentum", Dim(2, 1, -1));
    }
    if (const toml::node* a = doc.Find(engine, "thrust_pitch")) {
      thrust_pitch = doc.Quantity(*a, "engine.thrust_pitch", angle);
    }
    if (const toml::node* a = doc.Find(engine, "thrust_yaw")) {
      thrust_yaw = doc.Quantity(*a, "engine.thrust_yaw", angle);
    }
    if (const toml::node* a = doc.Find(engine, "nozzle_arm")) {
      nozzle_arm = doc.Quantity(*a, "engine.nozzle_arm", length);
    }
    if (d->engine != EngineType::kNone) {
      const std::string throttle =
          doc.Find(engine, "throttle")
              ? doc.String(*doc.Find(engine, "throttle"), "engine.throttle")
              : std::string("throttle");
      for (int k = 0; k < d->control_count; ++k) {
        if (control_symbols[k].name == throttle) d->throttle_control = k;
      }
      if (d->throttle_control < 0) {
        std::vector<std::string> names;
        for (const auto& s : control_symbols) names.push_back(s.name);
        doc.Fail(doc.Find(engine, "throttle") ? doc.At(*doc.Find(engine, "throttle")) : engine_at,
                 fmt::format("engine.throttle: no control '{}'{} (controls: {})", throttle,
                             DidYouMean(throttle, names), Join(names)));
      }
    }
    if (d->engine == EngineType::kStevensLewis) {
      add_variable("power", kPower, SystemUnit({}, sys));
      const toml::node& gearing = doc.Required(engine, "engine", "gearing", engine_at);
      const AircraftDocument::Fields g =
          doc.Entries(doc.AsTable(gearing, "engine.gearing"), "engine.gearing",
                      {"breakpoint", "below", "above"});
      d->gearing_breakpoint =
          doc.Number(doc.Required(g, "engine.gearing", "breakpoint", doc.At(gearing)),
                     "engine.gearing.breakpoint");
      d->gearing_below = doc.Numbers(doc.Required(g, "engine.gearing", "below", doc.At(gearing)),
                                     "engine.gearing.below");
      d->gearing_above = doc.Numbers(doc.Required(g, "engine.gearing", "above", doc.At(gearing)),
                                     "engine.gearing.above");
      for (const auto* c : {&d->gearing_below, &d->gearing_above}) {
        if (c->empty())
          doc.Fail(doc.At(gearing), "engine.gearing: polynomial coefficients are empty");
      }
    }
  }

  // [variables]: expressions of the variables above (and of earlier ones).
  const auto user_variables_section = section("variables", {}, false);
  const AircraftDocument::Fields& user_variables = user_variables_section.first;
  d->variable_count = compiler.LoadVariables(user_variables, kBaseVariableCount + d->control_count);

  // [tables]
  if (const toml::node* tables = doc.Find(sections, "tables")) {
    for (const auto& [name, node] : doc.Entries(doc.AsTable(*tables, "tables"), "tables", {})) {
      if (!IsIdentifier(name)) {
        doc.Fail(doc.KeyOf(*node), fmt::format("tables.{}: '{}' is not a name", name, name));
      }
      compiler.LoadTable(name, *node, d);
    }
  }

  // [engine] tables, now that the tables exist.
  if (d->engine == EngineType::kStevensLewis) {
    for (auto [key, index] :
         {std::pair{"idle", &d->idle_table}, std::pair{"military", &d->military_table},
          std::pair{"maximum", &d->maximum_table}}) {
      const std::string path = fmt::format("engine.{}", key);
      const toml::node& node = doc.Required(engine, "engine", key, engine_at);
      *index = compiler.FindTable(node, path, force, "thrust is a force");
    }
  } else if (d->engine == EngineType::kTable) {
    d->thrust_terms = compiler.LoadTerms(doc.Required(engine, "engine", "thrust", engine_at),
                                         "engine.thrust", true, force);
  }

  // [aerodynamics]
  const auto aerodynamics_section = section(
      "aerodynamics", std::vector<std::string>(kCoefficientNames, kCoefficientNames + 6), true);
  const AircraftDocument::Fields& aerodynamics = aerodynamics_section.first;
  for (int c = 0; c < kCoefficientCount; ++c) {
    if (const toml::node* node = doc.Find(aerodynamics, kCoefficientNames[c])) {
      d->coefficients[c] = compiler.LoadTerms(
          *node, fmt::format("aerodynamics.{}", kCoefficientNames[c]), false, Dimension{});
    }
  }
  d->tape = compiler.Finish();

  // [initial]: the default state (V is needed: the equations divide by it).
  const auto initial_section = section(
      "initial", {"V", "alpha", "beta", "phi", "theta", "p", "q", "r", "altitude", "power"}, true);
  const AircraftDocument::Fields& initial = initial_section.first;
  const SourceLocation& initial_at = initial_section.second;
  auto initial_value = [&](const char* key, const Dimension& dim) {
    const toml::node* node = doc.Find(initial, key);
    return node ? doc.Quantity(*node, fmt::format("initial.{}", key), dim) : 0.0;
  };
  doc.Required(initial, "initial", "V", initial_at);
  const double v0 = initial_value("V", speed);
  const double altitude0 = initial_value("altitude", length);
  doc.RequirePositive(*doc.Find(initial, "V"), "initial.V", v0,
                      "the airspeed: the equations divide by it");
  if (d->atmosphere == AtmosphereModel::kStevensLewis) {
    // The book's density factor (1 - 0.703e-5 h)^4.14, h in ft, vanishes here.
    const double ceiling = sys == UnitSystem::kEnglish ? 1 / 0.703e-5 : kFoot / 0.703e-5;
    if (!(altitude0 < ceiling)) {
      doc.Fail(doc.Find(initial, "altitude") ? doc.At(*doc.Find(initial, "altitude")) : initial_at,
               fmt::format("initial.altitude: {} {} is above the ceiling of the stevens_lewis "
                           "atmosphere ({:.0f} {})",
                           altitude0, SystemUnitText(length, sys), ceiling,
                           SystemUnitText(length, sys)));
    }
  }

  // The model's symbols: the F-16 built-ins' lists.
  info->source = doc.file();
  const Symbol v{"V", SystemUnitText(speed, sys), "true airspeed", v0};
  const Symbol alpha{"alpha", "rad", "angle of attack", initial_value("alpha", angle)};
  const Symbol beta{"beta", "rad", "sideslip angle", initial_value("beta", angle)};
  const Symbol phi{"phi", "rad", "roll angle", initial_value("phi", angle)};
  const Symbol theta{"theta", "rad", "pitch angle", initial_value("theta", angle)};
  const Symbol p{"p", "rad/s", "roll rate (body x)", initial_value("p", rate)};
  const Symbol q{"q", "rad/s", "pitch rate (body y)", initial_value("q", rate)};
  const Symbol r{"r", "rad/s", "yaw rate (body z)", initial_value("r", rate)};
  const std::string length_unit = SystemUnitText(length, sys);
  const Symbol altitude_parameter{"altitude", length_unit, "altitude (held fixed: air data only)",
                                  altitude0};
  switch (d->form) {
    case AircraftForm::kFull:
      info->states = {v,
                      alpha,
                      beta,
                      phi,
                      theta,
                      {"psi", "rad", "heading angle", 0.0},
                      p,
                      q,
                      r,
                      {"north", length_unit, "north position", 0.0},
                      {"east", length_unit, "east position", 0.0},
                      {"altitude", length_unit, "altitude (positive up)", altitude0}};
      if (d->engine == EngineType::kStevensLewis) {
        info->states.push_back(
            {"power", "percent", "engine power level (0..100)", initial_value("power", {})});
      }
      break;
    case AircraftForm::kFlight:
      info->states = {v, alpha, beta, phi, theta, p, q, r};
      break;
    case AircraftForm::kLongitudinal:
      info->states = {v, alpha, theta, q};
      break;
    case AircraftForm::kRollCoupling:
      info->states = {alpha, beta, p, q, r};
      break;
    case AircraftForm::kRollCouplingWithGravity:
      info->states = {alpha, beta, p, q, r, phi, theta};
      break;
  }
  info->parameters = control_symbols;
  const std::string inertia_unit = SystemUnitText(inertia, sys);
  std::vector<Symbol> common = {
      {"xcg", "1", "centre-of-mass position, fraction of cbar", xcg},
      {"mass", SystemUnitText(mass_dimension, sys), "mass", mass_slug},
      {"Ixx", inertia_unit, "roll moment of inertia", ixx},
      {"Iyy", inertia_unit, "pitch moment of inertia", iyy},
      {"Izz", inertia_unit, "yaw moment of inertia", izz},
      {"Ixz", inertia_unit, "product of inertia int x z dm", ixz},
      {"Ixy", inertia_unit, "product of inertia int x y dm", ixy},
      {"Iyz", inertia_unit, "product of inertia int y z dm", iyz},
      {"engine_momentum", SystemUnitText(Dim(2, 1, -1), sys),
       "engine angular momentum along +x body", engine_momentum},
      {"tv_pitch", "rad", "thrust-vector pitch angle", thrust_pitch},
      {"tv_yaw", "rad", "thrust-vector yaw angle", thrust_yaw},
      {"nozzle_arm", length_unit, "distance of the thrust point behind the c.g.", nozzle_arm},
      {"g", SystemUnitText(Dim(1, 0, -2), sys), "gravitational acceleration", gravity}};
  info->parameters.insert(info->parameters.end(), common.begin(), common.end());
  if (d->form == AircraftForm::kFlight || d->form == AircraftForm::kLongitudinal) {
    info->parameters.push_back(altitude_parameter);
  }
  if (d->form == AircraftForm::kRollCoupling || d->form == AircraftForm::kRollCouplingWithGravity) {
    info->parameters.push_back({"V", SystemUnitText(speed, sys), "true airspeed (held fixed)", v0});
    info->parameters.push_back(altitude_parameter);
  }
  for (const Symbol& control : control_symbols) {
    info->inputs.push_back(
        {"d_" + control.name, control.unit, control.name + " increment (feedback)", 0.0});
  }
  info->description += fmt::format(" ({} form, {} units)", ToString(d->form), ToString(sys));
  for (const Symbol& s : info->states) {
    d->equation_text.push_back(
        s.name + "' = six-degree-of-freedom rigid body (rigid_body.hpp) with the build-ups of " +
        doc.file());
  }
  (void)force;
}

}  // namespace bifctl
