"""The verdict engine: run the checks of the selected claims under a budget and decide verdicts.

Budgets and the :class:`~theorems.engine.budget.Context` every check receives are in
:mod:`theorems.engine.budget`.  :func:`run_claims` runs the checks of the selected claims
(:meth:`~theorems.engine.claims.Claim.evidence`: the declared sources, then the body), decides each
verdict from its evidence (:mod:`theorems.engine.evidence`), rolls the verdicts up over ``uses``,
finds the proof gaps and writes the witnesses of refutations.

Where the checks run
--------------------
``jobs=1`` (the default) runs them in this process; ``jobs=N`` in ``N`` worker processes (forked
from this one, so they start with every claim module loaded); ``scheduler="tcp://host:port"`` on a
Dask distributed cluster (the extra ``distributed``; every worker needs the package installed).  A
claim's evidence depends only on the seed and the claim -- never on the process it ran in, the other
claims that ran there, the machine's load or the time -- so the report is the same whichever way the
checks ran, up to the timings.  Workers return their evidence; the witness files are written here,
at the end, with a manifest of the run (``manifest.json``), as one unit with the report
(:class:`oracles.outputs.OutputSet`: every file is written under a temporary name, then all are
renamed into place, so a full disk keeps the previous witnesses, manifest and report together);
witness files the same claims left from an earlier run are removed, so a rerun never replays a stale
refutation.

Workers
-------
At most :data:`MAX_JOBS` worker processes, and never more than there are groups of claims to run
(claims of one module form a group).  A worker dies with its coordinator (``PR_SET_PDEATHSIG`` on
Linux), and the coordinator terminates them on an interrupt, so ``SIGTERM`` ends a run, workers
included, at once.
"""

from __future__ import annotations

import contextlib
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from theorems.engine.budget import Budget, Context, budget_named
from theorems.engine.claims import Claim, Registry
from theorems.engine.evidence import FINDINGS, Evidence, claim_verdict, proof_gaps, roll_up
from theorems.engine.witness import witness_file_name, witness_file_prefix, witness_text

__all__ = ["ClaimResult", "Report", "run_claims", "run_registry", "MAX_JOBS", "check_jobs"]

#: Most worker processes of one run (``--jobs``); a run never starts more than it has groups of claims.
MAX_JOBS = 64


def check_jobs(jobs: int) -> int:
    """``jobs`` as a number of worker processes, or ``ValueError`` naming the cap."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= MAX_JOBS:
        raise ValueError(f"jobs: expected 1..{MAX_JOBS} worker processes, found {jobs!r}")
    return jobs


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: str
    evidence: tuple[Evidence, ...]
    errors: tuple[str, ...] = ()
    proof_gap: tuple[str, ...] = ()
    elapsed: float = 0.0
    requested: bool = True
    #: the verdict of the claim's own evidence, before the claims it uses are taken into account
    own_verdict: str = ""
    #: for an ``ill-formed`` headline: the ill-formed claims it rests on
    rests_on: tuple[str, ...] = ()

    @property
    def finding(self) -> bool:
        """Whether this is a finding about the thesis: refuted, unjustified or ill-formed as printed
        (a labelled variant's failure never is)."""
        return self.verdict == self.own_verdict and self.verdict in FINDINGS and not self.claim.variant

    @property
    def witnesses(self) -> list[str]:
        return [e.witness.path for e in self.evidence if e.witness is not None and e.witness.path]


@dataclass(frozen=True)
class Report:
    results: tuple[ClaimResult, ...]
    budget: str
    seed: int
    elapsed: float
    started: str

    def by_verdict(self, *, variants: bool = False) -> dict[str, int]:
        """Headline verdict counts of the thesis's claims (``variants=True``: of the labelled variants)."""
        out: dict[str, int] = {}
        for r in self.results:
            if bool(r.claim.variant) == variants:
                out[r.verdict] = out.get(r.verdict, 0) + 1
        return out

    def findings(self) -> list[ClaimResult]:
        """The findings about the thesis: claims refuted, unjustified or ill-formed as printed."""
        return [r for r in self.results if r.finding]

    def get(self, claim_id: str) -> ClaimResult:
        for r in self.results:
            if r.claim.id == claim_id:
                return r
        raise KeyError(claim_id)


def run_claim(claim: Claim, budget: Budget, seed: int) -> ClaimResult:
    """Run one claim's check and decide its own verdict (no witness is written, no roll-up)."""
    t0 = time.perf_counter()
    ctx = Context(budget=budget, seed=int(seed), claim_id=claim.id, relations=claim.relations)
    errors: list[str] = []
    evs: list[Evidence] = []
    try:
        for ev in claim.evidence(ctx):
            if not isinstance(ev, Evidence):
                raise TypeError(f"check yielded {type(ev).__name__}, not Evidence")
            if ev.witness is not None and ev.witness.relation not in claim.relations:
                raise TypeError(f"a witness names relation {ev.witness.relation!r}, not declared by the claim")
            evs.append(ev)
    except Exception as exc:  # a check that raises is an engine error, reported, never a verdict
        # the exception's own message (hypothesis appends notes -- the failing case -- after it)
        message = " ".join(str(exc).split())[:500]
        errors.append(f"check raised {type(exc).__name__}" + (f": {message}" if message else ""))
        errors.append("".join(traceback.format_tb(exc.__traceback__)[-3:]).strip())
    if not errors:
        verdict, why = claim_verdict(evs, form=claim.form)
        errors.extend(why)
    else:
        verdict = "error"
    return ClaimResult(claim, verdict, tuple(evs), tuple(errors), (), time.perf_counter() - t0, own_verdict=verdict)


# -- running in other processes ------------------------------------------------------------------------
def _payload(r: ClaimResult) -> tuple[str, tuple[Evidence, ...], tuple[str, ...], float]:
    """What a worker sends back: everything but the claim (which the coordinator has)."""
    return (r.verdict, r.evidence, r.errors, r.elapsed)


def work(claim_id: str, budget: Budget, seed: int) -> tuple[str, tuple[Evidence, ...], tuple[str, ...], float]:
    """Worker side: run one registered claim by id (loading the claim modules if needed)."""
    import warnings

    from theorems.engine.claims import load_all

    with warnings.catch_warnings():
        # a Dask worker's own threads use the random module while a check draws: hypothesis notices the
        # global state move and warns, but no check uses that state (they draw from seeded generators)
        warnings.filterwarnings("ignore", message="Do not use the `random` module inside strategies")
        return _payload(run_claim(load_all().get(claim_id), budget, seed))


def work_group(claim_ids: list[str], budget: Budget, seed: int) -> list[tuple[str, Any]]:
    """Worker side: run the claims of one group in order (claims of one module share their caches --
    simulated runs, exact data -- when they run in the same process)."""
    return [(cid, work(cid, budget, seed)) for cid in claim_ids]


def _groups(claims: list[Claim]) -> list[list[str]]:
    """The claims grouped by the file that declares them, largest groups first (a deterministic
    order; which worker runs a group never changes its claims' evidence)."""
    by_file: dict[str, list[str]] = {}
    for c in claims:
        by_file.setdefault(c.origin.rsplit(":", 1)[0], []).append(c.id)
    return sorted(by_file.values(), key=lambda g: (-len(g), g[0]))


def _worker_signals() -> None:
    """Workers leave interrupts to the coordinator (SIGINT ignored: a terminal's Ctrl-C reaches the
    whole process group), die at once on the SIGTERM with which it terminates them (the handler a
    forked worker inherits from the coordinator is replaced by the default, and the signals the
    coordinator held back while forking are let through), and die with the coordinator (Linux's
    ``PR_SET_PDEATHSIG``: no worker outlives a coordinator that was killed)."""
    import os
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG
        if os.getppid() == 1:  # the coordinator died before the line above
            os._exit(1)
    except (OSError, AttributeError):  # not Linux: the coordinator's terminate() still ends the workers
        pass


def _results_in_processes(
    claims: list[Claim], budget: Budget, seed: int, jobs: int, progress: Callable[[Claim, Any], None] | None
) -> dict[str, tuple[str, tuple[Evidence, ...], tuple[str, ...], float]]:
    import multiprocessing as mp

    from theorems.engine.claims import REGISTRY

    foreign = [c.id for c in claims if c.id not in REGISTRY or REGISTRY.get(c.id) is not c]
    if foreign:
        raise ValueError(f"jobs > 1 runs registered claims only (not registered: {foreign[:3]})")
    from oracles.outputs import signals_held

    by_id = {c.id: c for c in claims}
    out: dict[str, Any] = {}
    groups = _groups(claims)
    with signals_held():  # an interrupt while forking is delivered once the pool can be terminated
        pool = mp.get_context("fork").Pool(
            processes=min(jobs, len(groups)), initializer=_worker_signals, maxtasksperchild=None
        )
    try:
        pending = {i: pool.apply_async(work_group, (g, budget, seed)) for i, g in enumerate(groups)}
        while pending:
            done = [i for i, f in pending.items() if f.ready()]
            for i in done:
                for cid, payload in pending.pop(i).get():
                    out[cid] = payload
                    if progress is not None:
                        progress(by_id[cid], payload)
            if not done:
                next(iter(pending.values())).wait(0.2)  # short waits: an interrupt is seen at once
        pool.close()
    except BaseException:
        pool.terminate()  # an interrupt or an error: stop every worker now
        raise
    finally:
        pool.join()
    return out


def _results_on_cluster(
    claims: list[Claim], budget: Budget, seed: int, scheduler: Any, progress: Callable[[Claim, Any], None] | None
) -> dict[str, tuple[str, tuple[Evidence, ...], tuple[str, ...], float]]:
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - the extra is not installed
        raise ValueError(
            "--scheduler needs the extra 'distributed': pip install 'learning-to-forget[distributed]'"
        ) from None
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout="30s")
    try:
        by_id = {c.id: c for c in claims}
        futures = {
            client.submit(work, cid, budget, seed, key=f"ltf-{seed}-{budget.name}-{cid}", pure=False): cid
            for cid in by_id
        }
        out: dict[str, Any] = {}
        for fut in as_completed(futures):
            cid = futures[fut]
            out[cid] = fut.result()
            if progress is not None:
                progress(by_id[cid], out[cid])
        return out
    finally:
        if not isinstance(scheduler, Client):
            client.close()


# -- witnesses -----------------------------------------------------------------------------------------
def _write_witnesses(
    results: list[ClaimResult], wd: Path, *, budget: Budget, seed: int, started: str, outputs: Any
) -> list[ClaimResult]:
    """Stage the run's witnesses and its manifest in ``outputs`` (an :class:`oracles.outputs.OutputSet`)
    with the stale files of these claims scheduled for removal; return the results with witness paths.
    Nothing appears in ``wd`` before the caller commits ``outputs``."""
    import hashlib
    import json

    from oracles.files import CaseFormatError, read_json

    entries = []
    out = []
    written: set[str] = set()
    for r in results:
        evs = list(r.evidence)
        seen: dict[str, int] = {}
        for i, ev in enumerate(evs):
            if ev.witness is None:
                continue
            n = seen.get(ev.witness.relation, 0)
            seen[ev.witness.relation] = n + 1
            name = witness_file_name(ev.witness, index=n)
            text = witness_text(ev.witness)
            outputs.stage(wd / name, text, what="witness file", follow_symlinks=False)
            written.add(name)
            evs[i] = ev.with_witness_path(str(wd / name))
            entries.append(
                {
                    "file": name,
                    "claim": r.claim.id,
                    "relation": ev.witness.relation,
                    "sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(),
                }
            )
        out.append(replace(r, evidence=tuple(evs)))
    # witness files of these claims left by an earlier run are stale: remove them (regular files only)
    for r in results:
        for old in sorted(wd.glob(witness_file_prefix(r.claim.id) + "*.json")):
            if old.name in written or old.is_symlink() or not old.is_file():
                continue
            try:  # the prefix of ch3.x.y also matches ch3.x.y.corrected: remove only this claim's files
                doc = read_json(old, 4 * 1024 * 1024, max_depth=8)
            except CaseFormatError:
                continue
            if isinstance(doc, dict) and doc.get("claim") == r.claim.id:
                outputs.remove(old)
    manifest = {
        "schema": "ltf-witness-manifest/1",
        "run": {"budget": budget.name, "seed": int(seed), "started": started},
        "claims": [r.claim.id for r in results],
        "witnesses": entries,
    }
    outputs.stage(wd / "manifest.json", json.dumps(manifest, indent=2) + "\n", what="manifest", follow_symlinks=False)
    return out


def run_claims(
    claims: Iterable[Claim],
    *,
    budget: Budget | str = "standard",
    seed: int = 0,
    witness_dir: str | Path | None = "witnesses",
    requested: Iterable[str] | None = None,
    progress: Callable[[Claim, ClaimResult | None], None] | None = None,
    jobs: int = 1,
    scheduler: Any = None,
    outputs: Any = None,
) -> Report:
    """Run every claim's check, decide verdicts, roll them up and find proof gaps; write the witnesses.

    Parameters
    ----------
    claims : iterable of Claim
    budget : Budget or str
    seed : int
        Every random choice derives from it and the claim id.
    witness_dir : path or None
        Where the witnesses (and ``manifest.json``) go; ``None`` writes none.
    outputs : oracles.outputs.OutputSet, optional
        Stage the witnesses there (the caller adds the report and commits them together); without
        it they are written before this returns.
    requested : iterable of str, optional
        The ids asked for (the others were added as what they use).
    progress : callable, optional
        ``progress(claim, None)`` before a claim runs in this process and ``progress(claim, result)``
        after it (with workers, only after).
    jobs : int
        Worker processes (1: run here; at most :data:`MAX_JOBS`).
    scheduler : str or distributed.Client, optional
        A Dask scheduler address (or client): run the claims on that cluster.

    Returns
    -------
    Report
        The same whatever ``jobs`` or ``scheduler`` (up to the timings).
    """
    b = budget_named(budget) if isinstance(budget, str) else budget
    jobs = check_jobs(jobs)
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    t0 = time.perf_counter()
    claims = list(claims)
    req = set(requested) if requested is not None else {c.id for c in claims}
    wd = Path(witness_dir) if witness_dir is not None else None
    results: list[ClaimResult] = []
    if scheduler is not None or int(jobs) > 1:

        def report_progress(c: Claim, payload: Any) -> None:
            if progress is not None:
                progress(c, ClaimResult(c, payload[0], payload[1], payload[2], (), payload[3], own_verdict=payload[0]))

        if scheduler is not None:
            payloads = _results_on_cluster(claims, b, int(seed), scheduler, report_progress)
        else:
            payloads = _results_in_processes(claims, b, int(seed), int(jobs), report_progress)
        for c in claims:
            v, evs, errs, el = payloads[c.id]
            results.append(ClaimResult(c, v, evs, errs, (), el, requested=c.id in req, own_verdict=v))
    else:
        for c in claims:
            if progress is not None:
                progress(c, None)
            r = replace(run_claim(c, b, int(seed)), requested=c.id in req)
            results.append(r)
            if progress is not None:
                progress(c, r)
    uses = {r.claim.id: r.claim.uses for r in results}
    heads = roll_up({r.claim.id: r.own_verdict for r in results}, uses)
    results = [replace(r, verdict=heads[r.claim.id][0], rests_on=heads[r.claim.id][1]) for r in results]
    gaps = proof_gaps({r.claim.id: r.verdict for r in results}, uses)
    results = [replace(r, proof_gap=tuple(gaps.get(r.claim.id, ()))) for r in results]
    if wd is not None:
        from oracles.outputs import OutputSet, check_folder

        check_folder(wd, what="--witness-dir")
        with OutputSet() if outputs is None else contextlib.nullcontext(outputs) as staged:
            results = _write_witnesses(results, wd, budget=b, seed=int(seed), started=started, outputs=staged)
            if outputs is None:
                staged.commit()
    return Report(tuple(results), b.name, int(seed), time.perf_counter() - t0, started)


def run_registry(registry: Registry, **kw: Any) -> Report:
    """Run every claim of a registry (tests use this with their own registry)."""
    return run_claims(list(registry), **kw)
