"""Every model behind one interface, found by name: run(params, scenario, settings) -> Response.

    entry = model_entry("mujoco")              # or "exudyn", "modal", "modal_deck", or "analytic[<reading>]"
    response = entry.run(params, Drop(0.2), entry.settings(quick=True))
    response = entry.run(params, Crossing(...), entry.settings())

The engines are the entries of ENGINE_NAMES (both scenarios); a reading of the method is
the entry "analytic[<reading>]" for any reading in the one reading syntax
(analytic/readings.py), which runs the drop; "modal" is the modal crossing model
(analytic/crossing.py), which runs crossings; "modal_deck" the 3D deck of a parameter set with a [deck]
(analytic/deck.py), which runs the drop. A model asked for a scenario it does not
simulate says so. compare/ asks the registry, never an if-chain of names.
"""

from dataclasses import dataclass

from analytic.readings import DEFAULT_READING, PRESETS, reading as check_reading  # the one reading syntax
from models.height_bound import height_bound
from models.scenario import Crossing, Drop

__all__ = ["CROSSING_MODELS", "DECK_MODELS", "DEFAULT_READING", "ENGINE_NAMES", "GUIDE_MODEL", "PRESETS", "ModelEntry", "check_model_inputs",
           "check_reading", "checked_model_name", "method_guide", "method_model", "method_name", "reading_of", "model_entry", "model_runner", "model_settings"]

ENGINE_NAMES = ("exudyn", "mujoco")
CROSSING_MODELS = ("exudyn", "mujoco", "modal")
DECK_MODELS = ("modal_deck", "exudyn_deck", "mujoco_deck")  # the 3D models of a parameter set's [deck] (models/deck.py): each drops and crosses


@dataclass(frozen=True)
class ModelEntry:
    """One model: its name, how its settings are made, and how it runs a scenario."""

    name: str
    settings_type: type
    quick_settings: dict
    simulate: object            # (params, height_m, settings) -> Response; None: no drop
    check: object               # (params, settings) -> None or a ValueError
    limit: object = None        # (params, design_Nm, settings, bound) -> LimitHeight; None: the guided search
    cross: object = None        # (params, crossing, settings) -> Response; None: no crossing
    accurate: object = None     # (the step a run used [s]) -> settings overrides of the model's accurate check

    def settings(self, quick: bool = False, **overrides):
        return self.settings_type(**((self.quick_settings if quick else {}) | overrides))

    def check_inputs(self, params, settings) -> None:
        self.check(params, settings)

    def run(self, params, scenario, settings):
        runners = {Drop: self.simulate and (lambda: self.simulate(params, scenario.height_m, settings)),
                   Crossing: self.cross and (lambda: self.cross(params, scenario, settings))}
        runner = runners.get(type(scenario))
        if not runner:
            offered = [kind.__name__ for kind, function in runners.items() if function]
            raise ValueError(f"{self.name}: scenario {type(scenario).__name__}: expected one of {', '.join(offered)}")
        return runner()

    def limit_height(self, params, design_Nm: float, settings, bound=None, guide=None, run=None):
        """Eq. 18 for this model (analytic/limit.py): the first height that reaches design_Nm and every interval
        where it is exceeded, searched up to `bound` (a HeightBound; default the models' range). A model with its
        own search (a reading of the method) scans its curve; any other is guided by `guide` (default the
        corrected method's scan of the same case) and confirms every crossing with its own runs, each by
        `run` (h -> Response: the caller's, to record, reuse or report the runs; default this model's drop)."""
        from analytic.limit import limit_height

        bound = height_bound(params) if bound is None else bound
        if self.limit is not None:
            return self.limit(params, design_Nm, settings, bound)
        guide = method_guide(params, design_Nm, bound) if guide is None else guide
        run = run or (lambda h: self.simulate(params, h, settings))
        return limit_height(lambda h: run(h).peak_midspan_moment_Nm, design_Nm, bound, guide)


def method_name(reading: str) -> str:
    """The registry's name of a reading of the method: analytic[<reading>]."""
    return f"analytic[{reading}]"


def reading_of(name: str) -> str | None:
    """The reading of a model name analytic[<reading>], else None."""
    return name[len("analytic["):-1] if name.startswith("analytic[") and name.endswith("]") else None


def checked_model_name(name: str, option: str = "--model") -> str:
    """A model name in the one syntax (an engine, modal, or analytic[<reading>] with a valid reading); a bare
    reading, the syntax before it, is read as analytic[<reading>] with a deprecation note on stderr (for one
    release). A ValueError names a name that is neither."""
    import sys

    if name in BUILDERS or reading_of(name) is not None:
        model_entry(name)  # an unknown reading is refused here
        return name
    try:
        check_reading(name)
    except ValueError:
        raise ValueError(f"{option} {name!r}: expected a model name: {', '.join(BUILDERS)} or analytic[<reading>] "
                         f"(a reading in the one reading syntax, e.g. analytic[{DEFAULT_READING}])") from None
    print(f"note: {option} {name}: a bare reading is deprecated; write {option} {method_name(name)}", file=sys.stderr)
    return method_name(name)


GUIDE_READING = "mechanics"
GUIDE_MODEL = method_name(GUIDE_READING)


def method_guide(params, design_Nm: float, bound=None, scan=None):
    """The corrected method's scan of M(h) for this case (up to `bound`, default the models' range), as the guide
    of a slow model's limit search; `scan`: that reading's limit search already made (it is not made again)."""
    from analytic.limit import Guide

    model = method_model(params, GUIDE_READING)
    return Guide(GUIDE_MODEL, model.peak_midspan_moment_Nm, scan or model.limit_height(design_Nm, bound))


def _exudyn() -> ModelEntry:
    from multibody.exudyn import ExudynSettings, simulate_drop
    from multibody.exudyn.crossing import simulate_crossing
    from multibody.exudyn.model import ACCURATE_SPECTRAL_RADIUS, ACCURATE_STEP_DIVISOR

    def accurate(step_s: float) -> dict:
        return {"max_step_s": step_s / ACCURATE_STEP_DIVISOR, "spectral_radius": ACCURATE_SPECTRAL_RADIUS}

    return ModelEntry("exudyn", ExudynSettings, {"element_count": 20, "max_step_s": 2e-3, "duration_s": 1.5},
                      simulate_drop, lambda params, settings: settings.check_inputs(params), cross=simulate_crossing,
                      accurate=accurate)


def _mujoco() -> ModelEntry:
    from multibody.mujoco import MujocoSettings, simulate_drop
    from multibody.mujoco.crossing import simulate_crossing

    # quick (--quick, a sweep spec's quick = true): 20 links at 0.2 ms without the curvature armature
    quick = {"link_count": 20, "max_step_s": 2e-4, "duration_s": 1.5, "curvature_armature_ratio": 0.0}
    return ModelEntry("mujoco", MujocoSettings, quick,
                      simulate_drop, lambda params, settings: settings.check_inputs(params), cross=simulate_crossing)


def _modal() -> ModelEntry:
    from analytic.crossing import CrossingSettings, simulate_crossing

    return ModelEntry("modal", CrossingSettings, {"mode_count": 10, "step_s": 1e-3}, None,
                      lambda params, settings: None, cross=simulate_crossing)


def _analytic(reading: str) -> ModelEntry:
    from analytic import AnalyticModel, MethodSettings
    from analytic.readings import reading as build_reading

    build_reading(reading)  # an unknown reading is refused here

    def simulate(params, height_m, settings):
        return AnalyticModel(params, reading, settings).run(height_m)

    def check(params, settings):
        AnalyticModel(params, reading, settings)

    def limit(params, design_Nm, settings, bound):
        return AnalyticModel(params, reading, settings).limit_height(design_Nm, bound)

    return ModelEntry(f"analytic[{reading}]", MethodSettings, {}, simulate, check, limit)


def _modal_deck() -> ModelEntry:
    from analytic.deck import DeckModel, DeckSettings, check_deck_inputs, simulate_drop
    from analytic.deck_crossing import simulate_deck_crossing
    from analytic.limit import limit_height

    def check(params, settings):
        check_deck_inputs(params)
        DeckModel(params, settings)

    def limit(params, design_Nm, settings, bound):
        return limit_height(DeckModel(params, settings).peak_midspan_moment_Nm, design_Nm, bound)

    return ModelEntry("modal_deck", DeckSettings, {"harmonic_count": 6, "output_step_s": 1e-3, "crossing_step_s": 1e-3},
                      simulate_drop, check, limit,
                      cross=simulate_deck_crossing)


def _exudyn_deck() -> ModelEntry:
    from multibody.exudyn.deck import ExudynDeckSettings, simulate_deck_drop
    from multibody.exudyn.deck_crossing import simulate_deck_crossing

    return ModelEntry("exudyn_deck", ExudynDeckSettings, {"element_count": 20},
                      simulate_deck_drop, lambda params, settings: settings.check_inputs(params), cross=simulate_deck_crossing)


def _mujoco_deck() -> ModelEntry:
    from multibody.mujoco.deck import MujocoDeckSettings, simulate_deck_crossing, simulate_deck_drop

    return ModelEntry("mujoco_deck", MujocoDeckSettings, {"link_count": 16}, simulate_deck_drop,
                      lambda params, settings: settings.check_inputs(params), cross=simulate_deck_crossing)


BUILDERS = {"exudyn": _exudyn, "mujoco": _mujoco, "modal": _modal, "modal_deck": _modal_deck,
            "exudyn_deck": _exudyn_deck, "mujoco_deck": _mujoco_deck}


def model_entry(name: str) -> ModelEntry:
    """The registry's entry for a model name: an engine, or "analytic[<reading>]"."""
    if name in BUILDERS:
        return BUILDERS[name]()
    if reading_of(name) is not None:
        return _analytic(reading_of(name))
    raise ValueError(f"model {name!r}: expected one of {', '.join(BUILDERS)} or analytic[<reading>]")


def model_settings(name: str, quick: bool = False, **overrides):
    """The settings of model `name` (quick: coarser, for a fast look; every page made with them says so)."""
    return model_entry(name).settings(quick, **overrides)


def model_runner(name: str, quick: bool = False, **overrides):
    """A function (params, height_m) -> Response for model `name` (any: an engine or analytic[<reading>]), with
    its limit search (runner.limit_height)."""
    entry = model_entry(name)
    settings = entry.settings(quick, **overrides)
    return _Runner(entry, settings)


def method_model(params, reading: str, **settings):
    """The method's own object for a reading (analytic.AnalyticModel: its stages and energy audit, its static
    state, its M(h) curve) with MethodSettings(**settings), for the studies that audit the method itself; a
    model's responses and limit heights go through model_runner like every other model's."""
    from analytic import AnalyticModel, MethodSettings

    return AnalyticModel(params, reading, MethodSettings(**settings))


def check_model_inputs(name: str, params, quick: bool = False) -> None:
    """What a model would refuse for this parameter set, raised before any computation (ValueError)."""
    entry = model_entry(name)
    entry.check_inputs(params, entry.settings(quick))


class RecordedRuns:
    """h -> Response of one model on one parameter set, each height run once; `runs` holds them (the caller's
    record of a limit search's runs, reused by its report)."""

    def __init__(self, runner, params):
        self.runner, self.params, self.runs = runner, params, {}

    def __call__(self, height_m: float):
        if height_m not in self.runs:
            self.runs[height_m] = self.runner(self.params, height_m)
        return self.runs[height_m]


@dataclass(frozen=True)
class _Runner:
    entry: ModelEntry
    settings: object

    def __call__(self, params, height_m):
        return self.entry.run(params, Drop(height_m), self.settings)

    def recording(self, params) -> RecordedRuns:
        return RecordedRuns(self, params)

    def limit_height(self, params, design_Nm: float, bound=None, guide=None, run=None):
        """The entry's limit search (ModelEntry.limit_height) with this runner's settings."""
        return self.entry.limit_height(params, design_Nm, self.settings, bound, guide, run)
