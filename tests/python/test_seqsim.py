"""The Python package against the command line: same numbers, bit for bit; arrays in every
layout; the exception types; the documented example (docs/python.md) runs as written.

Run by ctest ("python: ..."), with PYTHONPATH at the build tree's python/ and SEQSIM_CLI the
built command line."""

import csv
import os
import pathlib
import re
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import seqsim

CLI = os.environ["SEQSIM_CLI"]
SOURCE = pathlib.Path(os.environ["SEQSIM_SOURCE_DIR"])

# One descriptor of every family, cheap settings where a parameter allows.
FAMILY_DESCRIPTORS = ["d2", "surface-shell", "volume-spherical-rotation", "spin-image", "spherical-harmonics", "df",
                      "cf", "lbo-hks-fv", "klbo-wks-sv", "template-sphere-shepard"]
SAMPLES = {"d2.samples": 20000, "surface-shell.samples": 20000}


def params(names):
    """The cheap sample counts, for those of `names` that take them."""
    return {k: v for k, v in SAMPLES.items() if k.split(".")[0] in names}


PARAMETERS = params(FAMILY_DESCRIPTORS)


def cli(*args, check=True):
    return subprocess.run([CLI, *map(str, args)], check=check, capture_output=True, text=True)


@pytest.fixture(scope="session")
def walk(tmp_path_factory):
    directory = tmp_path_factory.mktemp("walk") / "walk"
    # 10 frames of 5 gait cycles: every other frame is in the same phase, so some pairs are truly
    # similar and the ROC numbers exist.
    cli("generate", "--motion", "walk", "--frames", 10, "--vertices", 1000, "-q", "-o", directory)
    return sorted(str(p) for p in directory.glob("*.obj"))


@pytest.fixture(scope="session")
def cli_run(walk, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "out"
    params = ",".join(f"{k}={v}" for k, v in PARAMETERS.items())
    cli(*walk, "-o", out, "-d", ",".join(FAMILY_DESCRIPTORS), "--param", params, "-q")
    return out


def test_features_and_matrices_equal_the_cli_files_bit_for_bit(walk, cli_run, tmp_path):
    out = tmp_path / "py"
    result = seqsim.run(walk, descriptors=FAMILY_DESCRIPTORS, parameters=PARAMETERS, output=out)
    assert result.descriptor_names == FAMILY_DESCRIPTORS
    assert result.rows == len(walk)
    for name in FAMILY_DESCRIPTORS:
        for suffix, array in ((".npy", result.distances(name)), (".features.npy", result.features(name))):
            cli_file = cli_run / f"{name}{suffix}"
            assert (out / f"{name}{suffix}").read_bytes() == cli_file.read_bytes(), name + suffix
            np.testing.assert_array_equal(array, np.load(cli_file))
    def untimed(path):  # frames.csv without its timing columns (*_ms)
        with open(path, newline="") as f:
            return [{k: v for k, v in row.items() if not k.endswith("_ms")} for row in csv.DictReader(f)]
    assert untimed(out / "frames.csv") == untimed(cli_run / "frames.csv")
    assert (out / "transitions.json").read_text() == (cli_run / "transitions.json").read_text()
    # The directory it wrote is a run the CLI's own commands accept.
    assert cli("eval", out, "-q").returncode == 0


def test_frames_as_arrays_in_any_layout_give_the_same_numbers(walk):
    meshes = [seqsim.read_mesh(p) for p in walk]
    by_path = seqsim.run(walk, descriptors=["d2", "volume-shell"], parameters=params(["d2"]))
    by_array = seqsim.run(meshes, descriptors=["d2", "volume-shell"], parameters=params(["d2"]), clips=["walk"] * len(walk))
    for name in ("d2", "volume-shell"):
        np.testing.assert_array_equal(by_path.features(name), by_array.features(name))
        np.testing.assert_array_equal(by_path.distances(name), by_array.distances(name))
    assert by_array.frames[0]["path"] == "<array 0>"
    assert by_array.frames[0]["clip"] == "walk"

    V, F = meshes[0]
    d2 = params(["d2"])
    reference = seqsim.describe("d2", V, F, d2)
    wide = np.zeros((V.shape[0], 6))
    wide[:, ::2] = V
    layouts = {
        "Fortran order": (np.asfortranarray(V), F),
        "a strided view": (wide[:, ::2], F),
        "int64 faces": (V, F.astype(np.int64)),
        "uint32 faces, Fortran": (V, np.asfortranarray(F.astype(np.uint32))),
    }
    for label, (v, f) in layouts.items():
        np.testing.assert_array_equal(seqsim.describe("d2", v, f, d2), reference, err_msg=label)
    # float32 vertices are read as their float64 values.
    v32 = V.astype(np.float32)
    np.testing.assert_array_equal(seqsim.describe("d2", v32, F, {"samples": 20000}),
                                  seqsim.describe("d2", v32.astype(np.float64), F, d2))


def test_one_frame_and_one_distance_match_the_run(walk):
    d2 = params(["d2"])
    result = seqsim.run(walk, descriptors=["d2", "surface-spherical-rotation"], parameters=d2)
    V, F = seqsim.read_mesh(walk[0])
    for name in ("d2", "surface-spherical-rotation"):
        v = seqsim.describe(name, V, F, d2 if name == "d2" else {})
        assert v.dtype == np.float64
        np.testing.assert_array_equal(v.astype(np.float32), result.features(name)[0])
    # Distances (rotation search included) between the run's own vectors.
    for name in ("d2", "surface-spherical-rotation"):
        a, b = result.features(name)[0].astype(np.float64), result.features(name)[3].astype(np.float64)
        assert abs(seqsim.distance(name, a, b, d2 if name == "d2" else {}) - result.distances(name)[0, 3]) <= 1e-6 * max(1.0, abs(result.distances(name)[0, 3]))


def test_result_arrays_share_memory_and_are_read_only(walk):
    result = seqsim.run(walk[:3], descriptors=["d2"], parameters=params(["d2"]))
    D = result.distances("d2")
    assert D.dtype == np.float32 and D.shape == (3, 3)
    assert not D.flags.writeable
    assert not D.flags.owndata  # a view of the result's own matrix
    del result
    assert np.isfinite(D).all()  # the view keeps the result alive


def test_catalogue_lists_every_descriptor_with_its_parameters():
    names = seqsim.descriptor_names()
    listed = re.findall(r"^([a-z0-9-]+)", cli("--list-descriptors").stdout, re.M)
    assert names == [n for n in listed if n in names] and len(names) == 50 and names[-1] == "fused"
    d2 = seqsim.descriptor_info("d2")
    assert d2["family"] and d2["citation"] and d2["metric"]
    assert "samples" in [p["name"] for p in d2["parameters"]]
    assert d2["invariance"]["rotation"] == "any"
    assert seqsim.descriptor_info("fused")["metric"] is None  # it combines its components' metrics
    assert [d["name"] for d in seqsim.descriptors()] == names


def test_errors_are_one_hierarchy_with_files_and_lines(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 oops\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(seqsim.InputError) as caught:
        seqsim.read_mesh(str(bad))
    assert caught.value.path == str(bad) and caught.value.line == 2
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, seqsim.Error)
    with pytest.raises(seqsim.InputError) as caught:
        seqsim.read_mesh(str(tmp_path / "missing.obj"))
    assert caught.value.line is None

    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    F = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    with pytest.raises(seqsim.OptionError):
        seqsim.describe("no-such-descriptor", V, F)
    with pytest.raises(seqsim.OptionError, match="samples"):
        seqsim.describe("d2", V, F, {"samples": -5})
    with pytest.raises(seqsim.InputError, match="refers to vertex 9"):
        seqsim.describe("d2", V, np.array([[0, 1, 9]]))
    with pytest.raises(seqsim.InputError, match="non-finite"):
        seqsim.describe("d2", np.where(V == 1, np.nan, V), F)
    with pytest.raises(seqsim.InputError, match="shape"):
        seqsim.describe("d2", V[:, :2], F)
    # A frame a descriptor cannot describe (no ray from this tetrahedron's faces hits its inside).
    with pytest.raises(seqsim.NumericalError, match="shape diameter") as caught:
        seqsim.describe("df", V, F)
    assert isinstance(caught.value, ArithmeticError)
    in_run = seqsim.run([(V, F)], descriptors=["df", "d2"])
    assert in_run.frames[0]["failed_descriptors"] == ["df"]
    assert np.isnan(in_run.features("df")).all() and np.isfinite(in_run.features("d2")).all()
    with pytest.raises(seqsim.OptionError):
        seqsim.run([str(bad)], descriptors=["d2"], on_error="sometimes")
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    with pytest.raises(seqsim.OutputError) as caught:
        seqsim.run([(V, F)], descriptors=["d2"], output=blocker)
    assert isinstance(caught.value, OSError)
    # A frame that cannot be read is that frame's failure, recorded, as in the CLI.
    result = seqsim.run([str(bad), (V, F), (V, F)], descriptors=["d2"], on_error="skip")
    assert [f["status"] for f in result.frames] == ["failed", "ok", "ok"]
    assert "bad.obj:2" in result.frames[0]["message"]


def test_run_directory_reads_a_cli_run(cli_run):
    run = seqsim.RunDirectory(cli_run)
    assert run.descriptor_names == FAMILY_DESCRIPTORS
    frames = run.frames
    assert len(frames) == 10 and frames[0]["status"] == "ok" and frames[0]["matrix_row"] == 0
    D = run.distances("d2")
    assert isinstance(D, np.memmap) and D.shape == (10, 10)
    assert run.features("d2").shape[0] == 10
    assert "transitions" in run.transitions
    assert run.eval is None or isinstance(run.eval, dict)
    with pytest.raises(seqsim.OptionError):
        run.distances("nosuch")
    with pytest.raises(seqsim.InputError):
        seqsim.RunDirectory(cli_run / "not-there")


def test_progress_callback_and_reference(walk):
    seen = []
    result = seqsim.run(walk, descriptors=["d2"], parameters=params(["d2"]), progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (len(walk), len(walk))
    assert [d for d, _ in seen] == sorted(set(d for d, _ in seen))
    assert result.reference["length"] > 0 and result.reference["up"] == "y"

    def give_up(done, total):
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        seqsim.run(walk, descriptors=["d2"], parameters=params(["d2"]), progress=give_up)


def test_run_assembled_frame_by_frame_equals_run(walk):
    builder = seqsim.Run(descriptors=["d2"], parameters=params(["d2"]))
    for path in walk:
        builder.add(path)
    assert len(builder) == len(walk)
    np.testing.assert_array_equal(builder.compute().distances("d2"),
                                  seqsim.run(walk, descriptors=["d2"], parameters=params(["d2"])).distances("d2"))


def test_ctrl_c_stops_a_run_keeping_what_finished(tmp_path):
    frames = tmp_path / "long"
    cli("generate", "--motion", "walk", "--frames", 200, "--vertices", 3000, "-q", "-o", frames)
    out = tmp_path / "out"
    script = textwrap.dedent(f"""
        import glob, seqsim
        seqsim.run(sorted(glob.glob({str(frames)!r} + "/*.obj")), descriptors=["cf", "df"], threads=1, output={str(out)!r})
        print("finished")
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=os.environ)
    # Interrupt once the run has started writing (the output directory is prepared before the first frame).
    deadline = time.time() + 60
    while not out.exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert "KeyboardInterrupt" in stderr, stderr
    assert "finished" not in stdout
    run = seqsim.RunDirectory(out)
    done = [f for f in run.frames if f["status"] == "ok"]
    assert 0 < len(done) < 200
    assert run.distances("cf").shape == (len(done), len(done))


def test_the_documented_example_runs(tmp_path, monkeypatch):
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no python example"
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace = {"SEQSIM_CLI": CLI}
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), namespace)


def test_evaluation_equals_seqsim_eval(walk, cli_run, tmp_path):
    # The CLI's eval.json on a copy of the run, then the same from Python, on the run and on arrays.
    copy = tmp_path / "run"
    subprocess.run(["cp", "-r", str(cli_run), str(copy)], check=True)
    cli("eval", copy, "-q")
    import json
    expected = {d["name"]: d["roc"][0] for d in json.loads((copy / "eval.json").read_text())["descriptors"]}
    got = seqsim.evaluate(str(cli_run), write=False)
    assert not (cli_run / "eval.json").exists()
    for name in ("d2", "volume-spherical-rotation"):
        for key in ("auc", "average_precision", "tpr_at_fpr_5", "equal_error_rate"):
            assert got[name][key] == expected[name][key], (name, key)
        assert got[name]["fpr"][0] == 0.0 and got[name]["tpr"][-1] == 1.0
    truth = seqsim.ground_truth([seqsim.read_mesh(p) for p in walk])
    assert truth["hausdorff"].shape == (10, 10) and truth["truly_similar"].dtype == bool
    assert truth["truly_similar"].any()
    from_arrays = seqsim.roc(np.load(cli_run / "d2.npy"), truth["truly_similar"])
    assert from_arrays["auc"] == expected["d2"]["auc"]
    assert from_arrays["average_precision"] == expected["d2"]["average_precision"]
    with pytest.raises(seqsim.OptionError):
        seqsim.roc(np.zeros((3, 3)), np.zeros((2, 2), dtype=bool))


def test_transitions_and_playlists_equal_the_cli(tmp_path):
    frames = tmp_path / "walk"
    cli("generate", "--motion", "walk", "--frames", 60, "--vertices", 1500, "-q", "-o", frames)
    out = tmp_path / "out"
    cli(frames, "-o", out, "-d", "template-frame-shepard", "-q")
    import json
    expected = json.loads((out / "transitions.json").read_text())["transitions"]
    result = seqsim.run(sorted(str(p) for p in frames.glob("*.obj")), descriptors=["template-frame-shepard"])
    got = seqsim.transitions(result)
    assert len(got) == len(expected) > 0
    for g, e in zip(got, expected):
        assert (g["from"]["frame"], g["to"]["frame"], g["in_graph"]) == (e["from_frame"], e["to_frame"], e["in_graph"])
        assert abs(g["cost"] - e["cost"]) <= 1e-12 * max(1.0, abs(e["cost"]))
    cli("path", out, "--walk", 120, "--seed", 3, "-q")
    walk = json.loads((out / "playlist.json").read_text())["frames"]
    mine = seqsim.playlist(result, walk=120, seed=3)
    assert [(p["frame"], p["via_transition"]) for p in mine] == [(w["frame"], w["via_transition"]) for w in walk]
    with pytest.raises(seqsim.OptionError):
        seqsim.transitions(result, descriptors="d2")
    # Refined, as `seqsim transitions --refine-frames`.
    cli("transitions", out, "--refine-frames", 3, "-q")
    expected = json.loads((out / "transitions.json").read_text())["transitions"]
    got = seqsim.transitions(result, refine_frames=3)
    assert len(got) == len(expected) > 0
    for g, e in zip(got, expected):
        assert (g["from"]["row"], g["to"]["row"], g["search_from"]["row"], g["search_to"]["row"]) == (
            e["from_row"], e["to_row"], e["search_from_row"], e["search_to_row"])
        assert abs(g["frame_cost"] - e["frame_cost"]) <= 1e-12 * max(1.0, abs(e["frame_cost"]))
    assert any((g["from"]["row"], g["to"]["row"]) != (g["search_from"]["row"], g["search_to"]["row"]) for g in got)
    # `seqsim path` walks the refined graph the saved settings name, as playlist() does.
    cli("path", out, "--walk", 120, "--seed", 3, "-q", "--name", "refined")
    walk = json.loads((out / "refined.json").read_text())["frames"]
    mine = seqsim.playlist(result, walk=120, seed=3, refine_frames=3)
    assert [(p["frame"], p["via_transition"]) for p in mine] == [(w["frame"], w["via_transition"]) for w in walk]
    with pytest.raises(seqsim.OptionError, match="refine-frames"):
        seqsim.transitions(result, refine_frames=-1)
    # A run with neighbour lists: transitions among the candidates it collected, as the CLI's
    # --neighbors run finds them; approximate lists with every frame a candidate are the exact ones.
    sparse_out = tmp_path / "sparse"
    cli(frames, "-o", sparse_out, "-d", "template-frame-shepard", "--neighbors", 10, "-q")
    expected = json.loads((sparse_out / "transitions.json").read_text())["transitions"]
    paths = sorted(str(p) for p in frames.glob("*.obj"))
    for approximate in [0, 60]:
        sparse = seqsim.run(paths, descriptors=["template-frame-shepard"], neighbors=10, neighbors_approximate=approximate)
        got = seqsim.transitions(sparse)
        assert len(got) == len(expected) > 0
        for g, e in zip(got, expected):
            assert (g["from"]["frame"], g["to"]["frame"], g["in_graph"]) == (e["from_frame"], e["to_frame"], e["in_graph"])
            assert abs(g["cost"] - e["cost"]) <= 1e-12 * max(1.0, abs(e["cost"]))
    with pytest.raises(seqsim.OptionError, match="playback band"):
        seqsim.transitions(sparse, min_gap=2.0)
    with pytest.raises(seqsim.OptionError, match="neighbors_approximate"):
        seqsim.run(paths[:3], descriptors=["d2"], neighbors=2, neighbors_approximate=1)


def test_neighbour_lists_equal_the_cli_and_the_dense_ranking(walk, tmp_path):
    names = ["d2", "volume-spherical-rotation"]
    out = tmp_path / "cli-neighbours"
    cli(*walk, "-o", out, "-d", ",".join(names), "--param", "d2.samples=20000", "--neighbors", 3, "--fps", 4,
        "--min-gap", 1, "--transition-descriptor", "volume-spherical-rotation", "-q")
    directory = seqsim.RunDirectory(out)
    dense = seqsim.run(walk, descriptors=names, parameters=params(names))
    result = seqsim.run(walk, descriptors=names, parameters=params(names), neighbors=3)
    assert result.rows == len(walk)
    for name in names:
        rows, distances = result.neighbors(name)
        assert rows.dtype == np.int32 and rows.shape == (len(walk), 3)
        assert not rows.flags.writeable
        cli_rows, cli_distances = directory.neighbors(name)
        np.testing.assert_array_equal(rows, cli_rows)
        np.testing.assert_array_equal(distances, cli_distances)
        matrix = dense.distances(name)
        for i in range(len(walk)):
            np.testing.assert_array_equal(distances[i], matrix[i, rows[i]])
            others = [j for j in range(len(walk)) if j != i and j not in rows[i]]
            assert all(matrix[i, j] >= distances[i, -1] for j in others)
    with pytest.raises(seqsim.OptionError, match="neighbour lists"):
        result.distances("d2")
    with pytest.raises(seqsim.OptionError, match="neighbour lists"):
        directory.distances("d2")
    with pytest.raises(seqsim.OptionError, match="dense matrices"):
        dense.neighbors("d2")
    assert directory.run_json["neighbors"] == 3
    # evaluate: ten frames, fewer pairs than the sample, so every pair: the dense run's numbers.
    dense_out = tmp_path / "cli-dense"
    cli(*walk, "-o", dense_out, "-d", ",".join(names), "--param", "d2.samples=20000", "--no-transitions", "-q")
    sparse_roc, dense_roc = seqsim.evaluate(str(out), write=False), seqsim.evaluate(str(dense_out), write=False)
    for name in names:
        assert sparse_roc[name]["auc"] == dense_roc[name]["auc"]
        assert sparse_roc[name]["average_precision"] == dense_roc[name]["average_precision"]


def test_frame_repairs_equal_the_cli(walk, tmp_path):
    holed = tmp_path / "holed"
    cli("perturb", pathlib.Path(walk[0]).parent, holed, "--holes", 0.02, "--noise", 0.002, "--seed", 4, "-q")
    frames = sorted(str(p) for p in holed.glob("*.obj"))[:4]
    out = tmp_path / "cli"
    cli(*frames, "-o", out, "-d", "d2,volume-shell", "--param", "d2.samples=20000", "--fill-holes", 500, "--smooth", 3,
        "--no-transitions", "-q")
    result = seqsim.run(frames, descriptors=["d2", "volume-shell"], parameters={"d2.samples": 20000}, fill_holes=500,
                        smooth=3, transitions=False)
    for name in ("d2", "volume-shell"):
        np.testing.assert_array_equal(result.distances(name), np.load(out / f"{name}.npy"))
    assert np.isfinite(result.distances("volume-shell")).all()
    plain = seqsim.run(frames, descriptors=["d2"], parameters={"d2.samples": 20000}, transitions=False)
    assert not np.array_equal(plain.distances("d2"), result.distances("d2"))
    with pytest.raises(seqsim.OptionError):
        seqsim.run(frames, descriptors=["d2"], smooth=-1)
