"""Scheduling (workflow/rules/common.smk "scheduling"): every simulation of the default profile has its expected
seconds as its priority, so the longest start first, and the numba warm-up jobs come before all of them."""
import re

from test_scaling_dag import REPO, jobs


def priorities(text):
    out = {}
    for j in jobs(text):
        p = re.search(r"^\s+priority: (\S+)$", j["block"], re.M)
        o = re.search(r"^\s+output: ([^,\s]+)", j["block"], re.M)
        out[o.group(1) if o else j["rule"]] = (j["rule"], float(p.group(1)) if p else 0.0)
    return out


def test_longest_simulations_first_and_warm_up_before_them(snakemake_in):
    res = snakemake_in("-n", "--forceall", "--cores", "2", "--configfile", REPO / "config" / "config.yaml")
    assert res.returncode == 0, res.stderr[-3000:]
    pr = priorities(res.stdout)
    forced = {p.split("/")[-2]: v for p, (rule, v) in pr.items() if rule == "simulate_forced"}
    # 96^2 to t = 60 > 64^2 to t = 30 > 48^2 to t = 15; a quarter step costs four times the steps
    assert forced["main"] > forced["base64"] > forced["res48"] > 0
    # 48^2, t = 10, dt_factor 100 against t = 15, 25 (priorities are whole seconds)
    assert abs(3 * forced["c10"] - 8 * forced["res48"]) <= 8
    sims = {p: v for p, (rule, v) in pr.items() if rule.startswith("simulate") and rule != "simulate_scaling"}
    decaying = [v for p, (rule, v) in pr.items() if rule == "simulate_decaying"]
    mixer = [v for p, (rule, v) in pr.items() if rule == "simulate_mixer"]
    assert min(decaying) > 0 and min(mixer) > 0
    warm = [v for p, (rule, v) in pr.items() if rule == "warm_jit"]
    assert warm and min(warm) > max(sims.values())
