"""Two campaigns on the same seeds, compared trial by trial: the paired exact test.

Trials are paired by ``trial_id`` (scene, object and seed index; the seeds must
agree). Each pair is a success or a failure in each campaign (by the referee); only
the discordant pairs carry information about a difference, so the test is McNemar's
exact test: under "no difference" a discordant pair is equally likely to go either
way, and the two-sided p-value is the binomial test of the count of one kind among
them (``scipy.stats.binomtest``). Per cell (object and scene) the same counts are
listed, so a reader sees where the campaigns differ, not only whether they do.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from executive.campaign.results import TrialResult
from executive.trial.record import TrialRecord

__all__ = ("PairedCell", "PairedComparison", "compare_campaigns")


@dataclass(frozen=True, slots=True, kw_only=True)
class PairedCell:
    """The paired counts of one set of trials (a cell, or all of them).

    Attributes:
        pairs: trials run in both campaigns.
        both: successes in both.
        only_a: successes in A and failures in B.
        only_b: successes in B and failures in A.
        neither: failures in both.
    """

    pairs: int
    both: int
    only_a: int
    only_b: int
    neither: int

    @property
    def successes_a(self) -> int:
        """Successes of campaign A among the pairs."""
        return self.both + self.only_a

    @property
    def successes_b(self) -> int:
        """Successes of campaign B among the pairs."""
        return self.both + self.only_b

    @property
    def discordant(self) -> int:
        """Pairs where the two campaigns disagree."""
        return self.only_a + self.only_b

    def mcnemar_p(self) -> float:
        """Two-sided exact McNemar p-value (1.0 when no pair is discordant)."""
        if self.discordant == 0:
            return 1.0
        from scipy.stats import binomtest

        return float(binomtest(self.only_b, self.discordant, 0.5).pvalue)


@dataclass(frozen=True, slots=True, kw_only=True)
class PairedComparison:
    """Campaign A against campaign B on the same trials.

    Attributes:
        total: the counts over every pair.
        cells: the counts per ``(object, scene)``.
        unpaired_a: trial ids only A has (or where B has an error).
        unpaired_b: trial ids only B has (or where A has an error).
        seed_mismatches: trial ids run in both but with different seeds.
    """

    total: PairedCell
    cells: Mapping[tuple[str, str], PairedCell]
    unpaired_a: tuple[str, ...]
    unpaired_b: tuple[str, ...]
    seed_mismatches: tuple[str, ...]


def _count(pairs: Iterable[tuple[bool, bool]]) -> PairedCell:
    both = only_a = only_b = neither = n = 0
    for a, b in pairs:
        n += 1
        both += a and b
        only_a += a and not b
        only_b += b and not a
        neither += not a and not b
    return PairedCell(pairs=n, both=both, only_a=only_a, only_b=only_b, neither=neither)


def compare_campaigns(
    a: Iterable[TrialResult], b: Iterable[TrialResult]
) -> PairedComparison:
    """Pair two campaigns' trials by id and count agreements and disagreements.

    Args:
        a: the first campaign's records (``read_results``).
        b: the second campaign's records.

    Returns:
        The paired counts; error records and trials one side lacks are listed
        as unpaired, trials whose seeds differ as mismatches (and not counted).
    """
    by_id_a = {r.trial_id: r for r in a if isinstance(r, TrialRecord)}
    by_id_b = {r.trial_id: r for r in b if isinstance(r, TrialRecord)}
    common = sorted(set(by_id_a) & set(by_id_b))
    mismatched = tuple(i for i in common if by_id_a[i].seed != by_id_b[i].seed)
    paired = [i for i in common if i not in mismatched]
    outcomes = {
        i: (by_id_a[i].referee.success, by_id_b[i].referee.success) for i in paired
    }
    keys = sorted({(by_id_a[i].object, by_id_a[i].scene) for i in paired})
    cells = {
        key: _count(
            v
            for i, v in outcomes.items()
            if (by_id_a[i].object, by_id_a[i].scene) == key
        )
        for key in keys
    }
    return PairedComparison(
        total=_count(outcomes.values()),
        cells=cells,
        unpaired_a=tuple(sorted(set(by_id_a) - set(by_id_b))),
        unpaired_b=tuple(sorted(set(by_id_b) - set(by_id_a))),
        seed_mismatches=mismatched,
    )
