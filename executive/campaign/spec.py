"""Campaign files (``configs/campaigns/*.yaml``) and the trials they plan.

A campaign file names a task tree, the scenes, the objects and the seeds.
:func:`load_campaign` validates it into a :class:`CampaignSpec`; :func:`plan_trials`
expands it into :class:`executive.trial.TrialRequest` values, one per scene, object
and seed, each with its ``trial_id``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from common import SPEC_CONFIG, ConfigError, line_of, load_yaml, parse_spec
from common.limits import MAX_SEED
from common.paths import configs_dir
from executive.trial.request import TrialRequest

__all__ = (
    "CampaignSpec",
    "RrdPolicy",
    "load_campaign",
    "plan_trials",
    "recording_path",
    "resolve_library",
    "resolve_task",
)

RrdPolicy = Literal["none", "failed", "all"]


@dataclass(frozen=True, slots=True, kw_only=True)
class CampaignSpec:
    """A campaign file, validated.

    Attributes:
        name: campaign name, used in the report.
        task: the task tree file, relative to the campaign file's directory or to
            ``configs/`` (first match wins), or absolute.
        args: values for the tree's arguments, the same for every trial.
        scenes: scene names (``configs/scenes/<name>.yaml``).
        objects: object ids (``configs/objects/<id>.yaml``).
        seeds: the per-trial seeds, used for every (scene, object) cell, so each
            object sees the same placements; their number is the trials per cell.
        max_sim_time_s: sim-time budget of one trial [s].
        reference: published successes per object and scene (the paper's Table 1),
            shown beside ours in the report.
        reference_trials: trials per cell behind ``reference``.
        reference_label: how the report names the reference column.
        library: a primitive library file of the user's own, relative to the
            campaign file or to ``configs/``, or ``None`` for the shipped one.
    """

    __pydantic_config__ = SPEC_CONFIG

    name: str
    task: str
    args: dict[str, str | int | float | bool] = field(default_factory=dict)
    scenes: Annotated[tuple[str, ...], Field(min_length=1)]
    objects: Annotated[tuple[str, ...], Field(min_length=1)]
    seeds: Annotated[
        tuple[Annotated[int, Field(ge=0, le=MAX_SEED)], ...], Field(min_length=1)
    ]
    max_sim_time_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 120.0
    reference: dict[str, dict[str, Annotated[int, Field(ge=0)]]] = field(
        default_factory=dict
    )
    reference_trials: Annotated[int, Field(ge=1)] = 10
    reference_label: str = "paper"
    library: str | None = None


def load_campaign(path: str | Path) -> CampaignSpec:
    """Read and validate a campaign file.

    Args:
        path: the YAML file.

    Returns:
        The campaign spec.

    Raises:
        ConfigError: the file is missing or does not match the schema.
    """
    data = load_yaml(path, what="campaign file")
    spec = parse_spec(CampaignSpec, data, source=path, what="campaign")
    for key in ("scenes", "objects", "seeds"):
        seen: set[object] = set()
        for index, value in enumerate(getattr(spec, key)):
            if value in seen:
                raise ConfigError(
                    f"{key} lists {value!r} twice",
                    source=path,
                    line=line_of(data, (key, index)),
                    fix="List each once (a campaign's trial ids must be unique)",
                )
            seen.add(value)
    return spec


def resolve_task(spec: CampaignSpec, campaign_path: str | Path) -> Path:
    """Find the campaign's task file.

    Args:
        spec: the campaign.
        campaign_path: the campaign file, for relative task paths.

    Returns:
        The absolute path of the task tree file.

    Raises:
        ConfigError: no such file.
    """
    task = Path(spec.task)
    candidates = (
        [task]
        if task.is_absolute()
        else [
            Path(campaign_path).parent / task,
            configs_dir() / task,
            Path.cwd() / task,
        ]
    )
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise ConfigError(
        f"task file {spec.task!r} not found",
        source=campaign_path,
        fix="Give a path relative to the campaign file or to configs/, "
        f"tried: {', '.join(str(c) for c in candidates)}",
    )


def resolve_library(spec: CampaignSpec, campaign_path: str | Path) -> Path | None:
    """Find the campaign's primitive library file, if it names one.

    Args:
        spec: the campaign.
        campaign_path: the campaign file, for relative paths.

    Returns:
        The absolute path, or ``None`` for the shipped library.

    Raises:
        ConfigError: no such file.
    """
    if spec.library is None:
        return None
    given = Path(spec.library)
    candidates = (
        [given]
        if given.is_absolute()
        else [Path(campaign_path).parent / given, configs_dir() / given]
    )
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise ConfigError(
        f"library file {spec.library!r} not found",
        source=campaign_path,
        fix=f"tried: {', '.join(str(c) for c in candidates)}",
    )


def recording_path(out_dir: str | Path, request: TrialRequest) -> Path:
    """Where a campaign keeps a trial's Rerun recording: named by id and seed.

    Args:
        out_dir: the campaign's output directory.
        request: the trial.

    Returns:
        ``OUT/rrd/<scene>__<object>__<index>__seed<seed>.rrd``.
    """
    name = f"{request.scene}__{request.object}__{request.index:02d}"
    return Path(out_dir) / "rrd" / f"{name}__seed{request.seed}.rrd"


def plan_trials(
    spec: CampaignSpec,
    campaign_path: str | Path,
    *,
    out_dir: str | Path | None = None,
    rrd_policy: RrdPolicy = "none",
    library: Path | None = None,
) -> tuple[TrialRequest, ...]:
    """Expand a campaign into its trials, in a fixed order.

    Args:
        spec: the campaign.
        campaign_path: the campaign file (resolves the task path).
        out_dir: the campaign's output directory (for per-trial .rrd paths).
        rrd_policy: which trials record (``failed``: all record, the worker keeps
            only failed trials' recordings).
        library: a primitive library file overriding the campaign's own
            (``lucy campaign --library``).

    Returns:
        The trials, scene-major, then object, then seed index.
    """
    task = resolve_task(spec, campaign_path)
    library = library or resolve_library(spec, campaign_path)
    args = TrialRequest.pairs(spec.args)
    trials: list[TrialRequest] = []
    for scene in spec.scenes:
        for obj in spec.objects:
            for index, seed in enumerate(spec.seeds):
                request = TrialRequest(
                    trial_id=f"{scene}/{obj}/{index:02d}",
                    index=index,
                    task=task,
                    scene=scene,
                    object=obj,
                    seed=seed,
                    budget_s=spec.max_sim_time_s,
                    args=args,
                    library=library,
                )
                if rrd_policy != "none" and out_dir is not None:
                    rrd = recording_path(out_dir, request)
                    request = dataclasses.replace(request, rrd=rrd)
                trials.append(request)
    return tuple(trials)
