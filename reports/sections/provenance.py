"""The Provenance section (profile, config, git commit, packages, run times, the resolved configuration) and the
stale-run warning and listing (run files made by another solver version than the current one, reports.provenance)."""
from __future__ import annotations

import datetime as _dt
import html

import yaml

from .. import captions, tables
from ..html import Section, Table, Text
from ..provenance import git_info, package_versions, read_benchmarks, rerun_commands, stale_hashes


def stale_warning_html(stale):
    """The one-line warning at the top of the report when some of its run files were made by another solver."""
    n = len(stale)
    return (f'<p class="verdict-fail" id="stale-warning"><strong>Warning:</strong> {n} run file'
            f'{"s" if n != 1 else ""} behind this report {"were" if n != 1 else "was"} made by another solver '
            f'version than the current one (solver_hash {html.escape(", ".join(stale_hashes(stale)))}, now '
            f'{html.escape(str(stale[0]["current"]))}); their numbers may be out of date. The files and how to '
            f'rerun them: <a href="#stale-runs">Provenance, stale runs</a>.</p>')


def stale_runs_html(stale, n_runs, current):
    """The provenance block on stale runs: how many of the report's run files came from another solver, which
    (path, their hash against the current one), and the commands that rerun them."""
    cur = html.escape(str(current))
    if not stale:
        return (f'<p id="stale-runs">Stale runs: 0 of {n_runs} run files; every run file was made by the current '
                f'solver (solver_hash <code>{cur}</code>).</p>')
    n = len(stale)
    rows = "".join(f"<tr><td><code>{html.escape(r['path'])}</code></td>"
                   f"<td><code>{html.escape(r['solver_hash'] or 'none (made before the hash existed)')}</code></td>"
                   f"<td><code>{html.escape(str(r['current']))}</code></td></tr>" for r in stale)
    every, exact = rerun_commands(stale)
    return (f'<p id="stale-runs" class="verdict-fail">Stale runs: {n} of {n_runs} run files were made by another '
            f'solver version than the current one (solver_hash <code>{cur}</code>); every number computed from '
            f'them may be out of date.</p>'
            f'<table class="stale-runs"><thead><tr><th>run file</th><th>its solver_hash</th>'
            f'<th>current solver_hash</th></tr></thead><tbody>{rows}</tbody></table>'
            f'<p>Rerun every simulation with <code>{html.escape(every)}</code>, or exactly these files with '
            f'<code>{html.escape(exact)}</code>.</p>')


def _provenance_section(p):
    git = git_info(p["repo"])
    versions = package_versions()
    bench = read_benchmarks(p["benchmarks"])
    kv = {
        "profile": p["profile"],
        "config files": ", ".join(p["configfiles"]) or "(none)",
        "git commit": git["describe"],
        "generated": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "packages": ", ".join(f"{k} {v}" for k, v in versions.items()),
    }
    dl = "<dl class=\"kv\">" + "".join(f"<dt>{html.escape(k)}</dt><dd>{html.escape(str(v))}</dd>"
                                     for k, v in kv.items()) + "</dl>"
    blocks = [Text(dl)]
    if p["run_files"]:
        blocks.append(Text(stale_runs_html(p["stale"], len(p["run_files"]), p["solver_hash"])))
    if not bench.empty:
        shown = bench.sort_values(["rule", "job"]).rename(columns={"s": "wall_time_s"})
        blocks.append(Table(fragment=tables.html_table(shown), caption=captions.runtime_total(bench),
                            id="table-benchmarks"))
    cfg_yaml = yaml.safe_dump(p["config"], sort_keys=False, default_flow_style=None)
    blocks.append(Text("<details><summary>Resolved configuration (after defaults)</summary><pre>"
                       + html.escape(cfg_yaml) + "</pre></details>"))
    return Section("Provenance", blocks, id="provenance")
