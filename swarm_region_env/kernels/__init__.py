"""Compiled (numba) kernels for the step's hot loops, one module per domain; :mod:`backend` chooses them once.

At the paper's 100 robots a step of small numpy calls is dominated by each call's fixed cost,
and a call into a kernel has one too; so a step makes few calls, each over the robots of all
swarms at once (a swarm index per robot): :func:`take_pass` (the regions' states
and the whole observation pass, from pymunk's body records: region frame, constraint terms,
neighbour table, spacing pairs, outside distances, wall vectors), :func:`force_command`,
the velocity update, :func:`paper_reward` or the learner's :func:`learner_reward`, the
observations (:func:`_observations`, :func:`learner_observations`), :func:`account` and
:func:`step_metrics`. These are the package's one implementation
of each; ``tests/oracles.py`` holds the numpy references the tests hold them to (same neighbours
and ties; values bit for bit, each kernel doing the reference's operations in its order, sums as
numpy's einsum sums them).

Neighbour search here is a uniform cell grid of the sensing radius (counting sort, then the
3×3 cells around each robot), which is what the paper's fixed sensing radius asks for; when
the robots are spread so thinly that the grid would have far more cells than robots, the
caller falls back to scipy's cKDTree.
"""

from __future__ import annotations

from swarm_region_env.kernels._jit import jit
from swarm_region_env.kernels.fused import (  # noqa: F401 (the kernels' one namespace)
    FusedPass,
    PassArrays,
    PassConstants,
    _observe_pass,
    take_pass,
)
from swarm_region_env.kernels.metrics import (  # noqa: F401 (the kernels' one namespace)
    METRIC_ARRAYS,
    METRIC_CONSTANTS,
    step_metrics,
)
from swarm_region_env.kernels.neighbors import (  # noqa: F401 (the kernels' one namespace)
    _MAX_CELLS_PER_ROBOT,
    _grid,
    _sense,
    _spacing,
    sense,
    spacing,
)
from swarm_region_env.kernels.observations import (  # noqa: F401 (the kernels' one namespace)
    LEARNER_ARRAYS,
    LEARNER_CONSTANTS,
    LEARNER_FIELDS,
    _observations,
    _wall_vectors,
    learner_observations,
    observations,
    wall_vectors,
)
from swarm_region_env.kernels.physics import (  # noqa: F401 (the kernels' one namespace)
    count_contacts,
    flow_velocity_targets,
    force_command,
    rows_of,
    semi_implicit_velocity,
    track_velocity,
)
from swarm_region_env.kernels.regions import (  # noqa: F401 (the kernels' one namespace)
    CLOSED_FORMS,
    PUBLISHED_END,
    PUBLISHED_FIRST,
    REGION_BLOCK,
    _outside_distances,
    _region_block,
    _region_states,
    _region_terms,
    constraint,
    constraint_derivatives,
    constraint_value,
    frame,
    nearest_points,
    outside_distances,
    region_states,
    region_terms,
    schedule_at,
)
from swarm_region_env.kernels.rewards import (  # noqa: F401 (the kernels' one namespace)
    ACCOUNT_ROWS,
    LEARNER_TERMS,
    PAPER_TERMS,
    LearnerRewardConstants,
    PaperRewardConstants,
    account,
    learner_reward,
    paper_reward,
    region_potential,
    saturated,
    tick,
)

__all__ = ["jit"]
