"""Number formatting the tables share."""


def mean_std(stat, digits, unit="success"):
    """One of qs-eval's summary statistics ({mean, std, n}: steps_to_success over the successful
    episodes, residual_entropy and invalid_actions over all) as "mean ± std"; "—" without values.

    With one value, "mean (1 UNIT)": qs-eval's std is the population one (sqrt(sum/n),
    actor/eval/episode_record.cpp), 0 for a single value, and "± 0.0" would read as a measured
    spread of nothing. So the ablation tables printed it; the models table, whose copy of this
    function printed "± 0.0", now does as well. UNIT names what n counts ("success" for steps to
    success, "episode" for the statistics over every episode)."""
    if not stat or stat.get("n", 0) == 0 or stat.get("mean") is None:
        return "—"
    if stat["n"] == 1:
        return f"{stat['mean']:.{digits}f} (1 {unit})"
    return f"{stat['mean']:.{digits}f} ± {stat['std']:.{digits}f}"


def thesis_mean_std(row, figure):
    """The thesis's "mean ± std" of FIGURE (steps_to_success, residual_entropy, invalid_actions)
    from its row of docs/reference/thesis_results.csv, in the digits the thesis printed."""
    return f"{row[figure + '_mean']} ± {row[figure + '_std']}"
