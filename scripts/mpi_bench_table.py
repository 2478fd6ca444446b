"""The numbers behind scripts/mpi_bench: one process against MPI ranks on the same cores."""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
          "--mca", "btl_vader_single_copy_mechanism", "none"]


def synth(binary, preset, out):
    path = os.path.join(out, "scene_" + preset)
    if not os.path.exists(os.path.join(path, "scene.json")):
        subprocess.run([binary, "synth", "--preset", preset, "--seed", "1", "--out", path], check=True,
                       stdout=subprocess.DEVNULL)
    return path


def timed(command):
    """Wall seconds and the largest peak RSS (MiB) of any process GNU time wrapped."""
    started = time.monotonic()
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - started
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr[-3000:]}")
    rss = [int(kib) / 1024 for kib in re.findall(r"^peak-rss-kib (\d+)$", result.stderr, re.M)]
    return wall, max(rss) if rss else 0.0


def run(binary, scene, out, ranks, threads):
    shutil.rmtree(out, ignore_errors=True)  # global products timed too
    rank = ["/usr/bin/time", "-f", "peak-rss-kib %M", binary, "run", "--scene", scene, "--out", out,
            "--threads", str(threads), "--progress", "none", "--no-report"]
    command = rank if ranks == 1 else MPIRUN + ["-np", str(ranks)] + rank
    wall, rss = timed(command)
    with open(os.path.join(out, "run.json")) as f:
        record = json.load(f)
    if not record["ok"]:
        sys.exit(f"{out}: the run did not succeed")
    nodes = {}
    for n in record["global_nodes"]:
        nodes[n["node"]] = nodes.get(n["node"], 0) + n["seconds"]
    return {"wall": wall, "rss": rss, "global": nodes, "tiles": record["tiles"]}


# The source paper's Goheung scene, which the projection scales to.
GOHEUNG = {"faces": 18.5e6, "photos": 1659, "photo_megapixels": 5472 * 3648 / 1e6, "tiles": 48}


def scene_size(scene):
    """Faces, photos and photo megapixels of a synth scene, from its files."""
    with open(os.path.join(scene, "tiles.json")) as f:
        tiles = json.load(f)["tiles"]
    faces = 0
    for t in tiles:
        with open(os.path.join(scene, t["mesh"]), "rb") as f:
            header = f.read(4096).split(b"end_header")[0].decode("ascii", "replace")
        faces += int(re.search(r"element face (\d+)", header).group(1))
    cams = os.path.join(scene, "colmap", "cameras.txt")
    with open(cams) as f:
        size = [line.split() for line in f if line.strip() and not line.startswith("#")][0]
    photos = len(os.listdir(os.path.join(scene, "images")))
    return {"faces": faces, "photos": photos, "photo_megapixels": int(size[2]) * int(size[3]) / 1e6, "tiles": len(tiles)}


# Per-tile nodes whose work grows with the photo pixels a face covers (windows read, texels baked),
# not with the faces alone.
READS_PHOTO_PIXELS = {"coarse_visibility", "photo_consistency", "vertex_adjust", "bake"}


def projection(record_dir, scene):
    """Node seconds of the one-rank run scaled to Goheung. DepthRender by photo pixels; the other
    global and after-tiles nodes and the per-tile nodes by faces; and, as the upper column, the nodes that read photos also by the
    photo pixels per face (Goheung has more of them per face than the synthetic scene)."""
    size = scene_size(scene)
    with open(os.path.join(record_dir, "run.json")) as f:
        record = json.load(f)
    per_node = {}
    for t in record["tiles"]:
        for n in t["nodes"]:
            per_node[n["node"]] = per_node.get(n["node"], 0) + n["seconds"]
    pixels = size["photos"] * size["photo_megapixels"]
    goheung_pixels = GOHEUNG["photos"] * GOHEUNG["photo_megapixels"]
    pixels_per_face = (goheung_pixels / GOHEUNG["faces"]) / (pixels / size["faces"])
    rows = []
    for n in record["global_nodes"]:
        if n["node"] == "depth_render":
            p = n["seconds"] / pixels * goheung_pixels
            rows.append((n["node"], n["seconds"], n["seconds"] / pixels, "photo megapixel", p, p))
        else:  # SceneIndex, Tileset: by faces
            p = n["seconds"] / size["faces"] * GOHEUNG["faces"]
            rows.append((n["node"], n["seconds"], n["seconds"] / size["faces"] * 1e6, "million faces", p, p))
    for node, seconds in sorted(per_node.items()):
        p = seconds / size["faces"] * GOHEUNG["faces"]
        rows.append((node, seconds, seconds / size["faces"] * 1e6, "million faces", p,
                     p * pixels_per_face if node in READS_PHOTO_PIXELS else p))
    print(f"\nProjection to Goheung ({GOHEUNG['faces'] / 1e6:.1f}M faces, {GOHEUNG['photos']} photos of "
          f"{GOHEUNG['photo_megapixels']:.1f} MP) from the 1-rank run ({size['faces']} faces, {size['photos']} photos of "
          f"{size['photo_megapixels']:.2f} MP); Goheung has {pixels_per_face:.1f}x the photo pixels per face\n")
    print("| node | measured s | s per unit | unit | projected core-hours, by faces | "
          "projected core-hours, photo-reading nodes also by pixels per face |")
    print("|---|---|---|---|---|---|")
    low = high = 0
    for node, seconds, per_unit, unit, by_faces, by_pixels in rows:
        low += by_faces
        high += by_pixels
        print(f"| {node} | {seconds:.2f} | {per_unit:.3g} | {unit} | {by_faces / 3600:.2f} | {by_pixels / 3600:.2f} |")
    print(f"| total | | | | {low / 3600:.2f} | {high / 3600:.2f} |")
    for machines, cores in ((1, 16), (4, 16), (16, 16)):
        print(f"- {machines} machine(s) x {cores} cores, at this run's per-core speed: "
              f"{low / (machines * cores) / 60:.0f} to {high / (machines * cores) / 60:.0f} min")


def comparable_tiles(folder):
    files = {}
    for root, _, names in os.walk(folder):
        for name in names:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                data = f.read()
            if name.endswith(".faces.json"):
                j = json.loads(data)
                j.pop("stats", None)
                data = json.dumps(j, sort_keys=True).encode()
            files[os.path.relpath(path, folder)] = data
    return files


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--utexgen", required=True)
    parser.add_argument("--preset", default="medium")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default="out/mpi_bench")
    a = parser.parse_args()
    if shutil.which("mpirun") is None:
        sys.exit("mpi_bench: mpirun not found (scripts/setup installs openmpi-bin)")
    scene = synth(a.utexgen, a.preset, a.out)
    configs = [("1 rank x 2 threads", 1, 2), ("2 ranks x 1 thread", 2, 1), ("3 ranks x 1 thread (2 cores)", 3, 1)]
    results = {name: [] for name, _, _ in configs}
    # Interleaved, so that a slow moment of the machine hits every configuration alike.
    for i in range(a.repeat):
        for name, ranks, threads in configs:
            out = os.path.join(a.out, f"run_{ranks}x{threads}")
            results[name].append(run(a.utexgen, scene, out, ranks, threads))
            print(f"{name}, run {i + 1}: {results[name][-1]['wall']:.1f} s", file=sys.stderr)
    base = statistics.median(r["wall"] for r in results[configs[0][0]])
    reference = comparable_tiles(os.path.join(a.out, f"run_{configs[0][1]}x{configs[0][2]}", "tiles"))
    print(f"\n{a.preset}, {a.repeat} runs each, interleaved; fresh output folders (global stage included)\n")
    print("| configuration | wall s (median) | runs | vs 1 rank x 2 threads | peak RSS of a rank MiB | "
          "DepthRender s | SceneIndex s | tiles per rank | tiles equal to 1 rank |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, ranks, threads in configs:
        rs = results[name]
        wall = statistics.median(r["wall"] for r in rs)
        per_rank = {}
        for t in rs[-1]["tiles"]:
            per_rank[t.get("rank", 0)] = per_rank.get(t.get("rank", 0), 0) + 1
        walls = " / ".join(f"{r['wall']:.1f}" for r in rs)
        spread = " / ".join(str(per_rank.get(k, 0)) for k in range(ranks))
        same = comparable_tiles(os.path.join(a.out, f"run_{ranks}x{threads}", "tiles")) == reference
        print(f"| {name} | {wall:.1f} | {walls} | {wall / base:.3f} | "
              f"{max(r['rss'] for r in rs):.0f} | {statistics.median(r['global'].get('depth_render', 0) for r in rs):.2f} | "
              f"{statistics.median(r['global'].get('scene_index', 0) for r in rs):.2f} | "
              f"{spread} | {'yes' if same else 'NO'} |")
    projection(os.path.join(a.out, f"run_{configs[0][1]}x{configs[0][2]}"), scene)


if __name__ == "__main__":
    main()
