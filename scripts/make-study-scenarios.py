#!/usr/bin/env python3
"""Write scenarios/study/*.toml: the main scenarios (scenarios/table6-9*.toml)
with only [experiment] name/description, [interpretation] and (for the
Griewank constant) [problem] function changed. Same seeds, runs, methods,
Table 5 settings and [paper] values as the main scenarios.

Run from the repository root: python3 scripts/make-study-scenarios.py
"""
import pathlib
import re

MAIN = {
    "rosenbrock": "scenarios/table6-rosenbrock.toml",
    "sphere": "scenarios/table7-sphere.toml",
    "griewank": "scenarios/table8-griewank.toml",
    "rastrigin": "scenarios/table9-rastrigin.toml",
}

# variant suffix -> (what it tests, [interpretation] lines)
VARIANTS = {
    "clamp-none": ("no velocity clamp", ['velocity_clamp = "none"']),
    "clamp-0.2": ("velocity clamp 0.2 of the range (the default, explicit)", ["velocity_clamp = 0.2"]),
    "clamp-0.5": ("velocity clamp 0.5 of the range (Vmax = Xmax; exact-centre artefact with clip)", ["velocity_clamp = 0.5"]),
    "clamp-1.0": ("velocity clamp 1.0 of the range", ["velocity_clamp = 1.0"]),
    "sampling-uniform": ("NEPSO samples K positions uniformly in the box (the default, explicit)", ['sampling = "uniform"']),
    "sampling-around-entries": ("NEPSO samples around repository entries", ['sampling = "around_entries"']),
    "sampling-bounding-box": ("NEPSO samples in the repository's bounding box", ['sampling = "bounding_box"']),
    "sampling-entries": ("NEPSO scores K repository entries themselves", ['sampling = "entries"']),
    "bw-h0.02": ("fixed bandwidth h = 0.02", ['bandwidth = "fixed"', "bandwidth_h = 0.02"]),
    "bw-h0.05": ("fixed bandwidth h = 0.05", ['bandwidth = "fixed"', "bandwidth_h = 0.05"]),
    "bw-h0.2": ("fixed bandwidth h = 0.2", ['bandwidth = "fixed"', "bandwidth_h = 0.2"]),
    "bw-h0.5": ("fixed bandwidth h = 0.5", ['bandwidth = "fixed"', "bandwidth_h = 0.5"]),
    "bw-scott": ("Scott's bandwidth rule", ['bandwidth = "scott"']),
    "bw-silverman": ("Silverman's bandwidth rule", ['bandwidth = "silverman"']),
    "sampling-entries-bw-scott": ("entries sampling with Scott's rule (the best NEPSO combination seen in optim.md)", ['sampling = "entries"', 'bandwidth = "scott"']),
    "sampling-around-entries-bw-scott": ("around-entries sampling with Scott's rule", ['sampling = "around_entries"', 'bandwidth = "scott"']),
    "bounds-clip-zero-velocity": ("bounds: clip and zero the velocity", ['bounds = "clip_zero_velocity"']),
    "bounds-reflect": ("bounds: reflect", ['bounds = "reflect"']),
    "bounds-random": ("bounds: redraw uniformly", ['bounds = "random"']),
    "ebest-per-particle": ("NEPSO e_best drawn per particle", ['e_best = "per_particle"']),
    "initial-swarm-extra": ("the initial swarm does not count as a generation", ['initial_swarm = "extra"']),
    "topology-global": ("local best = global best", ['topology = "global"']),
    "random-draw-per-particle": ("one random factor per particle (scalar phi)", ['random_draw = "per_particle"']),
    "initial-velocity-uniform": ("uniform initial velocities", ['initial_velocity = "uniform"']),
    "when-full-switch-eq17": ("NEPSO switches to eq. 17 once the repository is full", ['when_full = "switch_eq17"']),
    "nepso-rule-eq17-plus-ebest": ("NEPSO rule = eq. 17 plus an e_best term", ['nepso_rule = "eq17_plus_ebest"']),
    # Combinations of the options that moved NEPSO most in the single-option runs.
    "when-full-switch-eq17-clamp-none": ("NEPSO switches to eq. 17 when full, no velocity clamp", ['when_full = "switch_eq17"', 'velocity_clamp = "none"']),
    "when-full-switch-eq17-sampling-entries-bw-scott": ("switch to eq. 17 when full, entries sampling, Scott's rule", ['when_full = "switch_eq17"', 'sampling = "entries"', 'bandwidth = "scott"']),
    "when-full-switch-eq17-clamp-none-sampling-entries-bw-scott": ("switch to eq. 17 when full, no clamp, entries sampling, Scott's rule", ['when_full = "switch_eq17"', 'velocity_clamp = "none"', 'sampling = "entries"', 'bandwidth = "scott"']),
}

# Griewank constant: the standard 1/4000 on the paper's box.
GRIEWANK_EXTRA = {
    "griewank4000": ("standard Griewank 1/4000 on the paper's box [-400, 400]", []),
    "griewank4000-sampling-entries-bw-scott": ("standard Griewank 1/4000, entries sampling, Scott's rule", ['sampling = "entries"', 'bandwidth = "scott"']),
    "griewank4000-clamp-none": ("standard Griewank 1/4000, no velocity clamp", ['velocity_clamp = "none"']),
    "griewank4000-when-full-switch-eq17": ("standard Griewank 1/4000, NEPSO switches to eq. 17 when full", ['when_full = "switch_eq17"']),
    "griewank4000-when-full-switch-eq17-clamp-none": ("standard Griewank 1/4000, switch to eq. 17 when full, no clamp", ['when_full = "switch_eq17"', 'velocity_clamp = "none"']),
}


def make(text, name, desc, lines, function=None):
    text = re.sub(r'(?m)^name = ".*"$', f'name = "study/{name}"', text, count=1)
    text = re.sub(r'(?m)^description = ".*"$', f'description = "{desc}"', text, count=1)
    if function:
        text = re.sub(r'(?m)^function = ".*"$', f'function = "{function}"', text, count=1)
    assert "[interpretation]\n" in text
    text = text.replace("[interpretation]\n", "[interpretation]\n" + "".join(l + "\n" for l in lines), 1)
    header = f"# Interpretation study (generated by scripts/make-study-scenarios.py): {desc}.\n"
    return header + text


def main():
    out = pathlib.Path("scenarios/study")
    out.mkdir(parents=True, exist_ok=True)
    for fun, path in MAIN.items():
        base = pathlib.Path(path).read_text()
        for suffix, (desc, lines) in VARIANTS.items():
            name = f"{fun}-{suffix}"
            (out / f"{name}.toml").write_text(make(base, name, f"{fun}: {desc}", lines))
    base = pathlib.Path(MAIN["griewank"]).read_text()
    for name, (desc, lines) in GRIEWANK_EXTRA.items():
        (out / f"{name}.toml").write_text(make(base, name, desc, lines, "griewank-4000-paper-box"))


if __name__ == "__main__":
    main()
