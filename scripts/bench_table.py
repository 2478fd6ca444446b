"""The numbers behind scripts/bench: runs synth, run and eval, and prints the table."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time


def utexgen(binary, *args, quiet=True):
    started = time.monotonic()
    result = subprocess.run([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"utexgen {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-3000:]}")
    return time.monotonic() - started


def scene(binary, preset, out, tiles=None):
    name = preset + (f"_{tiles}" if tiles else "")
    path = os.path.join(out, "scene_" + name)
    if not os.path.exists(os.path.join(path, "scene.json")):
        args = ["synth", "--preset", preset, "--seed", "1", "--out", path]
        if tiles:
            args += ["--tiles", tiles]
        seconds = utexgen(binary, *args)
        print(f"synth {name}: {seconds:.1f} s", file=sys.stderr)
    return path


def run(binary, pipeline, scene_dir, out_dir, *extra):
    # A fresh folder, so the global depth maps and scene index are timed too, not reused.
    shutil.rmtree(out_dir, ignore_errors=True)
    wall = utexgen(binary, "run", pipeline, "--scene", scene_dir, "--out", out_dir, "--force", "--progress", "none", *extra,
                   "--no-report")
    with open(os.path.join(out_dir, "run.json")) as f:
        record = json.load(f)
    record["measured_wall_seconds"] = wall
    return record


def evaluate(binary, scene_dir, out_dir):
    utexgen(binary, "eval", "--scene", scene_dir, "--result", out_dir)
    with open(os.path.join(out_dir, "eval", "eval.json")) as f:
        return json.load(f)


def node_table(record):
    """Seconds per node instance (summed over tiles) and face-view pairs it handled."""
    nodes = {}
    for n in record.get("global_nodes", []):
        nodes.setdefault(n["node"], [0.0, 0.0])[0] += n["seconds"]
    for tile in record["tiles"]:
        for n in tile.get("nodes", []):
            entry = nodes.setdefault(n["node"], [0.0, 0.0])
            entry[0] += n["seconds"]
            stats = n.get("stats", {})
            entry[1] += stats.get("pairs", stats.get("pairs_in", stats.get("geometric_pairs", 0)))
    return nodes


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--utexgen", required=True)
    parser.add_argument("--preset", default="medium")
    parser.add_argument("--out", default="out/bench")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    binary = args.utexgen

    scene_dir = scene(binary, args.preset, args.out)
    rows = {}
    for name in ("utexgen", "tile_local"):
        out_dir = os.path.join(args.out, f"{args.preset}_{name}")
        record = run(binary, os.path.join("pipelines", name + ".json"), scene_dir, out_dir)
        rows[name] = (record, evaluate(binary, scene_dir, out_dir))

    print(f"\n## {args.preset}: per node (seconds summed over tiles; throughput in face-view pairs/s)\n")
    print("| node | utexgen s | utexgen Mpairs/s | tile_local s | tile_local Mpairs/s |")
    print("|---|---|---|---|---|")
    tables = {k: node_table(v[0]) for k, v in rows.items()}
    for node in sorted(set(tables["utexgen"]) | set(tables["tile_local"])):
        cells = []
        for k in ("utexgen", "tile_local"):
            seconds, pairs = tables[k].get(node, (None, 0))
            cells += ["—", "—"] if seconds is None else [f"{seconds:.2f}", f"{pairs / seconds / 1e6:.2f}" if pairs and seconds > 0 else "—"]
        print(f"| {node} | " + " | ".join(cells) + " |")

    print(f"\n## {args.preset}: whole run and quality\n")
    print("| pipeline | wall s | peak RSS MiB | PSNR dB | gross error % | tile-seam jump excess | jump control | seam error ratio | visibility error % | occluder % | coverage % |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, (record, ev) in rows.items():
        faces = ev.get("faces", {})
        seams = ev.get("seams", {})
        print(f"| {name} | {record['measured_wall_seconds']:.1f} | {record.get('peak_rss_mib', 0):.0f} | {ev['psnr']:.2f} | "
              f"{100 * ev['gross_error_rate']:.2f} | {seams.get('jump_excess', 0):.4f} | {seams.get('control_excess', 0):.4f} | "
              f"{seams.get('seam_error_ratio', 0):.3f} | "
              f"{100 * faces.get('visibility_error_rate', 0):.3f} | {100 * faces.get('occluder_rate', 0):.3f} | {100 * ev['coverage']:.1f} |")

    # The image cache holds up to its cap of whatever the scene's photos are, so a scene with more
    # photos fills more of it; the second cap is small enough to be full in every grid, so what
    # grows there grows outside the cache.
    print("\n## scaling: same tile size, more tiles (default pipeline)\n")
    print("| grid | tiles | photos | faces | image cache cap MiB | wall s | s per tile | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|---|")
    for cache_mib in (256, 64):
        for grid in ("2x2", "4x4"):
            sdir = scene(binary, "small", args.out, tiles=grid)
            record = run(binary, os.path.join("pipelines", "utexgen.json"), sdir,
                         os.path.join(args.out, f"scale_{grid}_{cache_mib}"), "--cache-mib", str(cache_mib))
            faces = sum(n.get("stats", {}).get("faces", 0) for t in record["tiles"] for n in t.get("nodes", [])
                        if n["node"] == "coarse_visibility")
            tiles = len(record["tiles"])
            print(f"| {grid} | {tiles} | {record.get('views', 0)} | {int(faces)} | {cache_mib} | {record['measured_wall_seconds']:.1f} | "
                  f"{record['measured_wall_seconds'] / tiles:.2f} | {record.get('peak_rss_mib', 0):.0f} |")


if __name__ == "__main__":
    main()
