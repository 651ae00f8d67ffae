"""test_raytree.py: the Python module (host/python/raytree_python.cpp) as a NumPy user meets it: analytic hits from
arrays, the same answers as `raytree cast` on the same rays, bad arrays with clear errors, the GIL released during a
render, a trimesh-style workflow (a PLY, rays from a grid, OpenCL against Embree), and the README's example as it is
written there. Run by tests/python/run.sh."""
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import raytree

RAYTREE = os.environ["RAYTREE_EXE"]
SCENES = os.environ["RAYTREE_SCENES"]


def square_and_sphere():
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    return raytree.Scene(vertices=v, triangles=f, spheres=np.array([[3.0, 0.0, 0.0, 1.0]]))


@pytest.mark.parametrize("backend", ["embree", "opencl"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_analytic_hits_and_nan_rays_as_misses(backend, dtype):
    scene = square_and_sphere()
    o = np.array([[0.5, 0.25, 5], [3, 0, 5], [10, 10, 5], [np.nan, 0, 5], [0, 0, np.inf]], dtype=dtype)
    d = np.tile(np.array([0, 0, -1], dtype=dtype), (5, 1))
    h = scene.cast(o, d, backend=backend)
    assert h["t"].dtype == np.float32 and h["primitive"].dtype == np.int32
    assert h["t"][0] == pytest.approx(5.0, abs=1e-5) and h["object"][0] == 0
    assert h["t"][1] == pytest.approx(4.0, abs=1e-5) and h["primitive"][1] == 2 and h["object"][1] == 1
    assert list(h["primitive"][2:]) == [-1, -1, -1] and np.all(np.isinf(h["t"][2:]))
    short = scene.cast(o, d, backend=backend, tmax=4.5)
    assert short["primitive"][0] == -1 and short["primitive"][1] == 2
    anyh = scene.cast(o, d, backend=backend, any_hit=True)
    assert anyh["primitive"][0] >= 0 and anyh["primitive"][2] == -1


def test_the_same_answers_as_the_cli(tmp_path):
    path = os.path.join(SCENES, "teapot.json")
    scene = raytree.load(path)
    rng = np.random.default_rng(3)
    n = 400
    o = np.column_stack([rng.uniform(-0.5, 0.5, n), rng.uniform(0.5, 1.5, n), np.full(n, 6.0)])
    d = np.column_stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), -np.ones(n)])
    rays = tmp_path / "rays.txt"
    np.savetxt(rays, np.hstack([o, d]), fmt="%.17g")
    for backend in ("embree", "opencl"):
        out = tmp_path / f"hits-{backend}.txt"
        subprocess.run([RAYTREE, "cast", path, "--rays", str(rays), "-o", str(out), "--quiet", "--backend", backend],
                       check=True)
        h = scene.cast(o, d, backend=backend)
        lines = out.read_text().splitlines()
        assert len(lines) == n
        hits = 0
        for i, line in enumerate(lines):
            if line == "miss":
                assert h["primitive"][i] == -1, (backend, i)
                continue
            t, prim, obj, _, _ = line.split()
            hits += 1
            assert h["t"][i] == np.float32(t), (backend, i)
            assert h["primitive"][i] == int(prim) and h["object"][i] == int(obj), (backend, i)
        assert hits > 40


def test_bad_arrays_give_clear_errors():
    scene = square_and_sphere()
    good = np.zeros((4, 3))
    with pytest.raises(raytree.InputError, match=r"origins: expected an \(N, 3\) float32 or float64 array, got shape \(4, 2\)"):
        scene.cast(np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="dtype int64"):
        scene.cast(np.zeros((4, 3), dtype=np.int64), good)
    with pytest.raises(raytree.InputError, match="not C-contiguous"):
        scene.cast(np.zeros((3, 4))[:, :3], np.zeros((3, 3)))
    with pytest.raises(raytree.InputError, match="same shape and dtype"):
        scene.cast(good, np.zeros((4, 3), dtype=np.float32))
    with pytest.raises(raytree.InputError, match="triangles"):
        raytree.Scene(vertices=good, triangles=np.array([[0, 1, 9]]))
    with pytest.raises(raytree.InputError, match=r"vertices: expected an \(N, 3\)"):
        raytree.Scene(vertices=np.zeros((4, 2)), triangles=np.array([[0, 1, 2]]))
    with pytest.raises(raytree.InputError, match="does not exist"):
        raytree.load("/nonexistent/scene.obj")
    with pytest.raises(raytree.RuntimeError, match="no-such-device"):
        scene.render(width=8, height=8, device="no-such-device")


def test_render_shape_and_gil_released():
    scene = raytree.load(os.path.join(SCENES, "whitted.json"))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        t0 = time.perf_counter()
        img = scene.render(width=96, height=72, spp=4, backend="embree")
        t1 = time.perf_counter()
    finally:
        done.set()
        counter.join()
    assert img.shape == (72, 96, 3) and img.dtype == np.float32 and img.mean() > 0.01
    during = [t for t in ticks if t0 < t < t1]
    # A thread holding the GIL for the whole render would leave the counter without a tick inside it.
    assert t1 - t0 < 0.02 or len(during) >= 3, (t1 - t0, len(during))
    pc = scene.render(width=32, height=24, backend="opencl")
    pe = scene.render(width=32, height=24, backend="embree")
    assert np.abs(pc - pe).mean() < 2e-3


def test_pick():
    scene = raytree.load(os.path.join(SCENES, "whitted.json"))
    p = scene.pick(40, 30, backend="embree", width=64, height=48)
    out = subprocess.run([RAYTREE, "pick", os.path.join(SCENES, "whitted.json"), "40", "30", "--backend", "embree",
                          "--width", "64", "--height", "48"], check=True, capture_output=True, text=True).stdout
    assert p["hit"] and f'object {p["object"]} ' in out and f'{p["kind"]} {p["kind_index"]}' in out


def ply_mesh(tmp_path):
    """A PLY mesh and the x, y range of a grid in front of it: the small dragon of ../shared/scenes when it is there."""
    for shared in (os.path.join(SCENES, "..", "..", "shared"), os.path.join(SCENES, "..", "..", "..", "shared")):
        dragon = os.path.join(shared, "scenes", "stanford_dragon", "dragon_vrip_res4.ply.gz")
        if os.path.exists(dragon):
            return dragon, (-0.12, 0.1), (0.04, 0.2)
    # A small generated one: a UV sphere of radius 1 as binary PLY.
    lat, lon = 16, 32
    verts = [(np.sin(np.pi * i / lat) * np.cos(2 * np.pi * j / lon), np.cos(np.pi * i / lat),
              np.sin(np.pi * i / lat) * np.sin(2 * np.pi * j / lon)) for i in range(lat + 1) for j in range(lon)]
    faces = []
    for i in range(lat):
        for j in range(lon):
            a, b = i * lon + j, i * lon + (j + 1) % lon
            c, e = a + lon, b + lon
            faces += [(a, c, b), (b, c, e)]
    path = tmp_path / "sphere.ply"
    with open(path, "wb") as f:
        f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\nproperty float x\n"
                f"property float y\nproperty float z\nelement face {len(faces)}\n"
                "property list uchar int vertex_indices\nend_header\n".encode())
        f.write(np.array(verts, dtype="<f4").tobytes())
        for tri in faces:
            f.write(bytes([3]) + np.array(tri, dtype="<i4").tobytes())
    return str(path), (-1.2, 1.2), (-1.2, 1.2)


def test_trimesh_style_workflow(tmp_path):
    path, xr, yr = ply_mesh(tmp_path)
    scene = raytree.load(path)
    # Rays from a 64 x 64 grid in front of the mesh, straight at it (-z).
    xs, ys = np.meshgrid(np.linspace(*xr, 64), np.linspace(*yr, 64))
    o = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 10.0)])
    d = np.tile([0.0, 0.0, -1.0], (xs.size, 1))
    cl = scene.cast(o, d, backend="opencl")
    em = scene.cast(o, d, backend="embree")
    hit_cl, hit_em = cl["primitive"] >= 0, em["primitive"] >= 0
    assert hit_cl.sum() > 100
    assert (hit_cl != hit_em).mean() < 0.005  # silhouette rays may differ between the two triangle tests
    both = hit_cl & hit_em
    assert np.abs(cl["t"][both] - em["t"][both]).max() < 1e-4


def test_the_readme_example_runs_as_written(capsys):
    """The ```python block after "<!-- python example -->" in README.md, run from the repository root."""
    source = os.path.dirname(os.path.abspath(SCENES))
    text = open(os.path.join(source, "README.md")).read()
    start = text.index("```python\n", text.index("<!-- python example -->")) + len("```python\n")
    code = text[start:text.index("\n```", start)]
    assert len(code.splitlines()) > 5, "README.md has no Python example"
    cwd = os.getcwd()
    os.chdir(source)
    try:
        exec(compile(code, "README.md (python example)", "exec"), {})
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "'selector'" in out  # raytree.devices()
    assert "'hit': True" in out  # the pick at the image centre hits the teapot
