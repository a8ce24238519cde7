"""qs-analysis flight-profile on a made-up step trace: invalid actions per episode by what they
hit and by action, the height profile's medians and quartiles, and the errors."""

HEADER = "seed,t,action,invalid,x,y,z,yaw,hit\n"


def test_invalid_actions_and_height_profile(qs_analysis, tmp_path):
    rows = []
    for seed in (1, 2):
        for t in range(1, 5):  # z = t + (seed - 1) / 2; seed 1 hits the floor going down at t = 2
            invalid = seed == 1 and t == 2
            rows.append(f"{seed},{t},{2 if invalid else 0},{int(invalid)},0,0,{t + (seed - 1) / 2},0,"
                        f"{'floor' if invalid else 'none'}\n")
    (tmp_path / "steps.csv").write_text(HEADER + "".join(rows))
    done = qs_analysis("flight-profile", "--every", "2", f"r={tmp_path}")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [
        "### r: invalid actions per episode (2 episodes, 0.5 per episode)",
        "",
        "| hit | per episode | share | median z (m) | forward | up | down | yaw-left | yaw-right | nothing |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
        "| floor | 0.50 | 100% | 2.00 | 0.00 | 0.00 | 0.50 | 0.00 | 0.00 | 0.00 |",
        "",
        "### r: height over the episode (m)",
        "",
        "| step | 1 | 2 | 4 |",
        "|---|---:|---:|---:|",
        "| median z | 1.25 | 2.25 | 4.25 |",
        "| quartiles | 1.12–1.38 | 2.12–2.38 | 4.12–4.38 |",
        "",
    ]


def test_errors(qs_analysis, tmp_path):
    done = qs_analysis("flight-profile", f"r={tmp_path}")
    assert done.returncode == 1 and done.stderr == f"flight-profile: {tmp_path}/steps.csv does not exist\n"
    (tmp_path / "steps.csv").write_text(HEADER)
    done = qs_analysis("flight-profile", f"r={tmp_path}")
    assert done.returncode == 2 and "no steps (was the evaluation run with --trace?)" in done.stderr
    done = qs_analysis("flight-profile", "--every", "0", f"r={tmp_path}")
    assert done.returncode == 2 and "--every 0: must be >= 1" in done.stderr
    done = qs_analysis("flight-profile", "r=")
    assert done.returncode == 2 and "r=: expected LABEL=EVAL_DIR" in done.stderr
