"""qs_analysis.records: each reader on small files with known contents, and the errors it gives
for files it cannot use (the file and line named)."""
import gzip
import json

import pytest

from qs_analysis import records
from qs_analysis.errors import InputError


def test_metrics_lines_are_read_with_their_integers_and_episode_stats(tmp_path, metrics):
    path = tmp_path / "metrics.jsonl"
    path.write_text(metrics(1, 8192, 0) + "\n" + metrics(2, 16384, 16, -11.5, 0.25, 0.75, 512))
    lines = records.read_metrics(str(path))
    assert len(lines) == 2  # the blank line skipped
    second = lines[1]
    assert (second["update"], second["policy_version"], second["env_steps"]) == (2, 2, 16384)
    assert second["episodes"] == {"episodes": 16, "mean_return": -11.5, "success_rate": 0.25,
                                  "mean_final_entropy": 0.75, "mean_invalid_actions": 3.0, "mean_steps": 512.0}
    assert second["dropped"] == {"unparsable": 0, "lost": 2}
    assert second["recording"]["chunks"] == 7 and second["recording"]["error"] == ""
    assert second["run_id"] == "r" and second["wall_time_s"] == 3.0


def test_metrics_integers_as_numbers_and_floats_as_protobuf_strings(tmp_path):
    # protobuf's parser accepts 64-bit integers as numbers too, and prints a non-finite float as a string.
    path = tmp_path / "m.jsonl"
    path.write_text(json.dumps({"update": 3, "env_steps": 24576.0, "episodes": {"episodes": 2, "mean_return": "NaN",
                                                                               "success_rate": "1"}}) + "\n")
    (m,) = records.read_metrics(str(path))
    assert m["update"] == 3 and m["env_steps"] == 24576 and isinstance(m["env_steps"], int)
    assert m["episodes"]["mean_return"] != m["episodes"]["mean_return"]  # nan
    assert m["episodes"]["success_rate"] == 1.0
    # Fields protobuf left out are at their default.
    assert m["episodes"]["mean_final_entropy"] == 0.0 and m["episodes"]["mean_steps"] == 0.0


def test_metrics_validation_result_is_read(tmp_path, metrics):
    line = json.loads(metrics(5, 40960, 3))
    line["validation"] = {"policy_version": "4", "env_steps": "32768", "episodes": 20, "seed_base": "100001",
                          "mode": "sampled", "success_256": 0.5, "success_512": "0.75", "best": True, "wall_time_s": 9.5}
    path = tmp_path / "m.jsonl"
    path.write_text(json.dumps(line) + "\n")
    v = records.read_metrics(str(path))[0]["validation"]
    assert (v["policy_version"], v["env_steps"], v["seed_base"]) == (4, 32768, 100001)
    assert v["success_512"] == 0.75 and v["mode"] == "sampled" and v["best"] is True


@pytest.mark.parametrize("text, error", [
    ("{not json\n", "m.jsonl:2: not JSON"),
    ('{"update": "1", "episodes": {"episodes": 1}}\n', 'm.jsonl:2: no "env_steps"'),
    # The flat format of the writer before protobuf's printer: the episode count at the top level.
    ('{"update": 1, "env_steps": 8192, "episodes": 16, "mean_return": -13.0}\n',
     'm.jsonl:2: "episodes" is 16, not the EpisodeStats object'),
    ('{"env_steps": "8192"}\n', 'm.jsonl:2: no "episodes", not the EpisodeStats object'),
    ('{"env_steps": "81x92", "episodes": {}}\n', 'm.jsonl:2: "env_steps" is "81x92", not an integer'),
    ('{"env_steps": "1", "episodes": {"episodes": 1, "mean_return": "high"}}\n',
     'm.jsonl:2: "episodes.mean_return" is "high", not a number'),
    ("[1, 2]\n", "m.jsonl:2: not a JSON object"),
])
def test_bad_metrics_lines_are_named_by_file_and_line(tmp_path, metrics, text, error):
    path = tmp_path / "m.jsonl"
    path.write_text(metrics(1, 8192, 0) + text)
    with pytest.raises(InputError) as e:
        records.read_metrics(str(path))
    assert str(e.value).startswith(f"{tmp_path}/{error}")


def test_training_wall_clock_sums_the_pieces_a_run_went_on_in():
    # wall_time_s counts from each learner's start: 3 updates, then a resumed piece of 2.
    curve = [{"wall_time_s": w} for w in (20.0, 35.5, 50.0, 18.0, 33.0)]
    assert records.training_wall_s(curve, "m.jsonl") == 83.0
    assert records.training_wall_s([], "m.jsonl") == 0.0
    with pytest.raises(InputError, match=r'^m.jsonl:2: no "wall_time_s"$'):
        records.training_wall_s([{"wall_time_s": 1.0}, {}], "m.jsonl")
    with pytest.raises(InputError, match=r'^m.jsonl:1: "wall_time_s" is "soon", not a number$'):
        records.training_wall_s([{"wall_time_s": "soon"}], "m.jsonl")


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(InputError, match=f"^{tmp_path}/none.jsonl does not exist$"):
        records.read_metrics(str(tmp_path / "none.jsonl"))
    with pytest.raises(InputError, match=f"^{tmp_path}/summary.json does not exist$"):
        records.read_summary(str(tmp_path / "summary.json"))


def test_summary_keys_it_lacks_are_named(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text('{"method": "greedy", "steps_to_success": {"mean": null, "std": null, "n": 0}}')
    s = records.read_summary(str(path))
    assert s["method"] == "greedy" and s["steps_to_success"]["mean"] is None
    with pytest.raises(InputError, match=f'^{path}: no "scenario"$'):
        s["scenario"]
    with pytest.raises(InputError, match=f'^{path}: no "std_err"$'):
        s["steps_to_success"]["std_err"]
    path.write_text('{"method": ')
    with pytest.raises(InputError, match=f"^{path}:1: not JSON"):
        records.read_summary(str(path))


def test_evaluation_csv_files_plain_or_gzipped(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "episodes.csv").write_text("seed,success\n1,1\n2,0\n")
    (tmp_path / "b").mkdir()
    with gzip.open(tmp_path / "b" / "episodes.csv.gz", "wt") as f:
        f.write("seed,success\n7,0\n")
    assert records.read_records(str(tmp_path / "a"), "episodes.csv", ("seed",)) == [
        {"seed": "1", "success": "1"}, {"seed": "2", "success": "0"}]
    assert records.read_records(str(tmp_path / "b"), "episodes.csv") == [{"seed": "7", "success": "0"}]


def test_evaluation_csv_file_errors(tmp_path):
    with pytest.raises(InputError, match=f"^{tmp_path}/episodes.csv does not exist$"):
        records.read_records(str(tmp_path), "episodes.csv")
    (tmp_path / "episodes.csv").write_text("seed,success\n1,1\n2\n")
    with pytest.raises(InputError, match=f"^{tmp_path}/episodes.csv:3: not the 2 fields of the header$"):
        records.read_records(str(tmp_path), "episodes.csv")
    (tmp_path / "episodes.csv").write_text("seed,success\n1,1\n")
    with pytest.raises(InputError, match=f"^{tmp_path}/episodes.csv: no column stuck$"):
        records.read_records(str(tmp_path), "episodes.csv", ("seed", "stuck"))
    (tmp_path / "steps.csv.gz").write_bytes(b"not gzip")
    with pytest.raises(InputError, match=f"^cannot read {tmp_path}/steps.csv.gz"):
        records.read_records(str(tmp_path), "steps.csv")


THESIS = """# figures
# table,scenario,method,success_t256,steps_to_success_mean
5.1,single-room,rl,0.98,180.4
5.1,single-room,random,0.00,
5.2,multi-room,rl,0.61,246.9
"""


def test_thesis_rows_keep_the_thesis_text_and_figures_are_floats(tmp_path):
    path = tmp_path / "thesis.csv"
    path.write_text(THESIS)
    rows = records.read_thesis(str(path))
    assert rows[0] == {"table": "5.1", "scenario": "single-room", "method": "rl", "success_t256": "0.98",
                       "steps_to_success_mean": "180.4"}
    figures = records.thesis_figures(str(path), "5.1")
    assert set(figures) == {("single-room", "rl"), ("single-room", "random")}
    assert figures[("single-room", "random")]["success_t256"] == 0.0
    assert figures[("single-room", "random")]["steps_to_success_mean"] is None  # empty: not in that table


def test_thesis_errors(tmp_path):
    path = tmp_path / "thesis.csv"
    path.write_text(THESIS.replace("5.1,single-room,random,0.00,", "5.1,single-room,random,0.00"))
    with pytest.raises(InputError, match=f"^{path}:4: 4 fields where the header has 5$"):
        records.read_thesis(str(path))
    path.write_text("table,scenario\n5.1,x\n")
    with pytest.raises(InputError, match="no header comment '# table,...'"):
        records.read_thesis(str(path))


def test_the_repository_thesis_files_are_found():
    # The commands read the thesis's figures from the repository the package is in.
    assert records.thesis_figures(records.THESIS_RESULTS)[("multi-room", "rl")]["success_t512"] == 0.97
    assert {r["method"] for r in records.read_thesis(records.THESIS_TESTS)} >= {"ablate-depth"}
