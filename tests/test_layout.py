"""The code's shape, held: no import circle in the package or the baselines (function-local imports counted),
and no module above 450 lines."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("swarm_region_env", "baselines")


def _modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            out[name.removesuffix(".__init__")] = path
    return out


def _imports(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module → the package modules it imports anywhere in its body (``from pkg import sub`` counts as
    importing ``pkg.sub`` where that is a module, else ``pkg``)."""
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                subs = [f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in modules]
                targets = subs if len(subs) == len(node.names) else [node.module, *subs]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle, as the modules along it, or None."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(v: str) -> list[str] | None:
        state[v] = 1
        path.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return [*path[path.index(w):], w]
            if w not in state and (found := visit(w)):
                return found
        state[v] = 2
        path.pop()
        return None

    for v in sorted(graph):
        if v not in state and (found := visit(v)):
            return found
    return None


def test_no_import_circle_in_the_package_or_the_baselines():
    assert _cycle(_imports(_modules())) is None, " → ".join(_cycle(_imports(_modules())))


def test_the_circle_finder_finds_one():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_module_above_450_lines():
    long = {str(p.relative_to(ROOT)): n for p in _modules().values() if (n := len(p.read_text().splitlines())) > 450}
    assert not long, long


def test_no_function_takes_more_than_12_parameters():
    wide = []
    for path in _modules().values():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                a = node.args
                names = [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)] + [a.vararg, a.kwarg]
                count = sum(1 for x in names if x is not None and x not in ("self", "cls"))
                if count > 12:
                    wide.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({count})")
    assert not wide, wide


def test_the_kernels_index_constants_are_their_names_positions():
    """Every tuple a kernel reads by compile-time index, and every packed layout, has one constant per name,
    in the names' order: generated from the named layout, held to it here."""
    import importlib

    from swarm_region_env import kernels
    from swarm_region_env.interfaces.learner import learner_layout
    from swarm_region_env.metrics import STEP_KEYS

    # the modules (the kernels' namespace has a function named observations)
    km, ko, kr, kw = (importlib.import_module(f"swarm_region_env.kernels.{m}") for m in ("metrics", "observations",
                                                                                        "regions", "rewards"))

    groups = [
        (km.METRIC_ARRAYS, [km.A_SWARM, km.A_OUTSIDE, km.A_F, km.A_NEAREST, km.A_PAIRS, km.A_D2, km.A_WALL, km.A_X,
                            km.A_XO, km.A_FORCES, km.A_T, km.A_NEW_PAIRS, km.A_NEW_WALLS, km.A_LOST, km.A_CONTACTS]),
        (km.METRIC_CONSTANTS, [km.C_DT, km.C_R, km.C_TOL, km.C_WALLS, km.C_FAR_SIDE, km.C_FORMATION_D2,
                               km.C_SCORE_D2]),
        (ko.LEARNER_ARRAYS, [ko.L_Y, ko.L_V, ko.L_REL, ko.L_XO_DOT, ko.L_C, ko.L_C_DOT, ko.L_S, ko.L_S_DOT,
                             ko.L_THETA_DOT, ko.L_SWARM, ko.L_OUTSIDE, ko.L_NEIGHBORS, ko.L_WALL_VEC, ko.L_WALL_DIST,
                             ko.L_COS, ko.L_SIN]),
        (ko.LEARNER_CONSTANTS, [ko.Q_EXTENT, ko.Q_VSCALE, ko.Q_SPACING, ko.Q_WALL_RANGE, ko.Q_SPEED, ko.Q_OFFSETS,
                                ko.Q_LO, ko.Q_HI]),
        (ko.LEARNER_FIELDS, [ko.F_POS, ko.F_VEL, ko.F_OUT, ko.F_PHASE, ko.F_NPOS, ko.F_NVEL, ko.F_MASK, ko.F_WALL,
                             ko.F_WALL_DIST, ko.F_SPEED]),
        (kw.ACCOUNT_ROWS, [kw.W_REWARDS, kw.W_PAPER, kw.W_SWARM, kw.W_SLOT, kw.W_ROBOT, kw.W_WALL, kw.W_OUTSIDE]),
        (kr.STATE_ARRAYS, [kr.R_XO, kr.R_XO_DOT, kr.R_ANGLE, kr.R_S, kr.R_S_DOT, kr.R_S_DDOT, kr.R_C, kr.R_C_DOT,
                           kr.R_C_DDOT, kr.R_C_INV]),
    ]
    for names, constants in groups:
        assert constants == list(range(len(names))), names
    assert tuple(learner_layout(12, speed=True)) == ko.LEARNER_FIELDS  # the layout the offsets are read by
    columns = {"time": km.K_TIME, "robots": km.K_ROBOTS, "lost": km.K_LOST, "fraction_inside": km.K_INSIDE,
               "fraction_strictly_inside": km.K_STRICT, "max_outside_distance": km.K_MAX_OUT,
               "min_pair_distance": km.K_MIN_NEAR, "min_pair_distance_over_rs": km.K_MIN_RS,
               "robots_inside_walls": km.K_IN_WALLS, "centroid_lag": km.K_LAG,
               "robots_before_obstacle": km.K_BEFORE, "max_force": km.K_MAX_F, "mean_force": km.K_MEAN_F,
               "effort": km.K_EFFORT, "collisions_began": km.K_NEW_PAIRS, "wall_hits_began": km.K_NEW_WALLS,
               "fraction_in_formation": km.K_FORMED}
    assert all(STEP_KEYS[i] == key for key, i in columns.items())
    assert kernels.METRIC_ARRAYS is km.METRIC_ARRAYS and kernels.LEARNER_FIELDS is ko.LEARNER_FIELDS
