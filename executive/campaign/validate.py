"""Checking a whole campaign before its first trial: nothing runs if anything is wrong.

A typo in the last object of a campaign file must not wait until every valid cell
has run. :func:`validate_campaign` loads every scene and object it names, reads the
task tree with its includes and the campaign's arguments, and checks the reference
table names only listed cells; each problem is an :class:`common.InputError` naming
the campaign file and the line of the entry (or the tree file and its line).
"""

from __future__ import annotations

from pathlib import Path

from common import ConfigError, line_of, load_yaml
from common.errors import UnknownNameError
from executive.campaign.spec import CampaignSpec, resolve_library, resolve_task
from executive.trees import default_registry, load_tree

__all__ = ("validate_campaign",)


def validate_campaign(
    spec: CampaignSpec, campaign_path: str | Path, *, library: Path | None = None
) -> None:
    """Check everything a campaign names, before anything runs.

    Args:
        spec: the campaign (from :func:`executive.campaign.load_campaign`, which
            has checked its own keys, seeds and duplicates).
        campaign_path: the campaign file, for lines and relative paths.
        library: a primitive library file overriding the campaign's own.

    Raises:
        InputError: an unknown or malformed scene, object or task tree, a bad tree
            argument, or a reference cell outside the campaign.
    """
    from world.scene.objects import load_object_spec
    from world.scene.spec import load_scene_spec

    path = Path(campaign_path)
    data = load_yaml(path, what="campaign file")
    for key, loader in (("scenes", load_scene_spec), ("objects", load_object_spec)):
        for index, name in enumerate(getattr(spec, key)):
            try:
                loader(name)
            except UnknownNameError as exc:
                raise ConfigError(
                    f"{key}: unknown {exc.kind} {name!r}",
                    source=path,
                    line=line_of(data, (key, index)),
                    choices=exc.available,
                    fix=f"Use a name from configs/{key}/ or a file path",
                ) from None
    task = resolve_task(spec, path)
    load_tree(task, registry=default_registry(), args=dict(spec.args))
    chosen = library or resolve_library(spec, path)
    if chosen is not None:
        from primitives import PrimitiveLibrary

        PrimitiveLibrary.load(chosen)
    for obj, cells in spec.reference.items():
        if obj not in spec.objects:
            raise ConfigError(
                f"reference names object {obj!r}, which the campaign does not run",
                source=path,
                line=line_of(data, ("reference", obj)),
                choices=spec.objects,
                fix="Add it to objects: or remove its reference row",
            )
        for scene in cells:
            if scene not in spec.scenes:
                raise ConfigError(
                    f"reference {obj}: names scene {scene!r}, which the campaign "
                    "does not run",
                    source=path,
                    line=line_of(data, ("reference", obj, scene)),
                    choices=spec.scenes,
                )
