"""Sizes above the library's limits raise ValueError with the library's
message, and the interpreter lives on. Each case runs in its own
interpreter: before the limits reached Python, `swarm=10**12` ended the
process in a Rust allocation failure (an abort no `except` can catch), so
a case that aborts must fail its own subprocess, not the test session."""

import re
import subprocess
import sys
import textwrap

import pytest

BOX3 = "[(-1.0, 1.0)] * 3"
CASES = {
    "swarm": (f"nepso.Optimizer('canonical', {BOX3}, swarm=10**12, generations=5, seed=1)",
              r"field `swarm`: 1000000000000 is above the maximum 1000000"),
    "generations": (f"nepso.Optimizer('canonical', {BOX3}, swarm=10, generations=10**15, seed=1)",
                    r"field `generations`: 1000000000000000 is above the maximum 10000000"),
    "dimension": ("nepso.Optimizer('variant3', [(-1.0, 1.0)] * 100001)",
                  r"field `dimension`: 100001 is above the maximum 100000"),
    "k": (f"nepso.Optimizer('nepso', {BOX3}, k=10**6)", r"field `k`: 1000000 is above the maximum 100000"),
    "m": (f"nepso.Optimizer('nepso', {BOX3}, m=10**8)", r"field `m`: 100000000 is above the maximum 10000000"),
    # Within every maximum, but 40 bytes x 10^6 particles x 10^5 dimensions.
    "memory": ("nepso.Optimizer('canonical', [(-1.0, 1.0)] * 100000, swarm=10**6)",
               r"field `swarm`: the run would need about .* of memory, more than this machine's"),
    "negative": (f"nepso.Optimizer('canonical', {BOX3}, swarm=-1)",
                 r"swarm: got -1; allowed: an integer from 0 to 2\^64 - 1"),
    "too-many-bits": (f"nepso.Optimizer('canonical', {BOX3}, generations=10**30)",
                      r"generations: got 10{30}; allowed"),
    "episode-steps": ("nepso.biped.parameter_names({'sim': {'t_pre': 1e9}})",
                      r"sim.t_pre`?: t_pre / dt = 1000000000 / 0.001 = 1000000000000 steps is above the maximum 1000000"),
    "perturbed-copies": ("nepso.biped.parameter_names({'robust': {'episodes': 10**6}})",
                         r"robust.episodes`?: 1000000 is above the maximum 10000"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_a_size_above_its_limit_is_a_value_error_in_a_live_interpreter(case):
    call, message = CASES[case]
    code = textwrap.dedent(f"""
        import nepso
        try:
            {call}
        except ValueError as e:
            print("ValueError:", e)
        else:
            print("accepted")
        print("alive")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, f"the interpreter died ({out.returncode}):\n{out.stderr}"
    lines = out.stdout.splitlines()
    assert lines[-1] == "alive", out.stdout
    assert lines[0].startswith("ValueError:"), out.stdout
    assert re.search(message, lines[0]), lines[0]


def test_a_non_finite_parameter_is_not_finite_not_missing():
    import nepso

    names = nepso.biped.parameter_names()
    lo, hi = zip(*nepso.biped.parameter_bounds())
    params = {n: (a + b) / 2 for n, a, b in zip(names, lo, hi)}
    for bad in [float("nan"), float("inf")]:
        with pytest.raises(ValueError, match=rf"(?i)parameter `{names[0]}` is {bad}, which is not finite"):
            nepso.biped.evaluate(dict(params, **{names[0]: bad}), unchecked=True)


# The same limits through the three entry points: the library's message
# (raised here by the extension), and `nepso check` of a scenario with the
# same value (the CLI), in the same words (tests/limits_entry_points.rs
# compares the library and the CLI in Rust).
ENTRY_CASES = {
    "swarm-max": ("swarm", 10**6 + 1),
    "swarm-min": ("swarm", 1),
    "generations-max": ("generations", 10**7 + 1),
    "generations-min": ("generations", 0),
    "k-max": ("k", 10**5 + 1),
    "k-min": ("k", 0),
    "m-max": ("m", 10**7 + 1),
    "m-min": ("m", 0),
}


@pytest.mark.parametrize("case", list(ENTRY_CASES))
def test_python_and_the_cli_give_the_same_message(case, tmp_path):
    import nepso
    from conftest import nepso_bin

    field, value = ENTRY_CASES[case]
    sizes = {"swarm": 10, "generations": 5, "k": 3, "m": 20}
    sizes[field] = value
    with pytest.raises(ValueError) as info:
        nepso.Optimizer("nepso", [(-1.0, 1.0)] * 3, profile="literal", seed=1, **sizes)
    py = re.search(rf"field `{field}`: (.*)", str(info.value)).group(1)
    scenario = tmp_path / "s.toml"
    scenario.write_text(textwrap.dedent(f"""
        [experiment]
        name = "limits"
        seed = 1
        runs = 2

        [problem]
        kind = "function"
        function = "sphere"
        dimension = 3

        [[methods]]
        name = "NEPSO"
        algorithm = "nepso"
        swarm = {sizes["swarm"]}
        generations = {sizes["generations"]}
        k = {sizes["k"]}
        m = {sizes["m"]}
    """))
    out = subprocess.run([str(nepso_bin()), "check", str(scenario)], capture_output=True, text=True)
    assert out.returncode != 0, out.stdout
    cli = re.search(rf"field `methods\[0\]\.{field}`: (.*)", out.stdout).group(1).strip()
    assert py == cli
