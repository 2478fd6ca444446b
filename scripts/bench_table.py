"""The numbers behind scripts/bench: runs synth, run and eval, and prints the table."""
import argparse
import filecmp
import json
import os
import shutil
import statistics
import subprocess
import sys
import time


def utexgen(binary, *args, quiet=True):
    started = time.monotonic()
    result = subprocess.run([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"utexgen {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-3000:]}")
    return time.monotonic() - started


def scene(binary, preset, out, tiles=None, photo_format=None):
    name = preset + (f"_{tiles}" if tiles else "") + (f"_{photo_format}" if photo_format else "")
    path = os.path.join(out, "scene_" + name)
    if not os.path.exists(os.path.join(path, "scene.json")):
        args = ["synth", "--preset", preset, "--seed", "1", "--out", path]
        if tiles:
            args += ["--tiles", tiles]
        if photo_format:
            args += ["--photo-format", photo_format]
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


def compare(binary, preset, out):
    """The default pipeline against the per-tile baseline on one scene: node times and quality."""
    scene_dir = scene(binary, preset, out)
    rows = {}
    for name in ("utexgen", "tile_local"):
        out_dir = os.path.join(out, f"{preset}_{name}")
        record = run(binary, os.path.join("pipelines", name + ".json"), scene_dir, out_dir)
        rows[name] = (record, evaluate(binary, scene_dir, out_dir))

    print(f"\n## {preset}: per node (seconds summed over tiles; throughput in face-view pairs/s)\n")
    print("| node | utexgen s | utexgen Mpairs/s | tile_local s | tile_local Mpairs/s |")
    print("|---|---|---|---|---|")
    tables = {k: node_table(v[0]) for k, v in rows.items()}
    for node in sorted(set(tables["utexgen"]) | set(tables["tile_local"])):
        cells = []
        for k in ("utexgen", "tile_local"):
            seconds, pairs = tables[k].get(node, (None, 0))
            cells += ["—", "—"] if seconds is None else [f"{seconds:.2f}", f"{pairs / seconds / 1e6:.2f}" if pairs and seconds > 0 else "—"]
        print(f"| {node} | " + " | ".join(cells) + " |")

    print(f"\n## {preset}: whole run and quality\n")
    print("| pipeline | wall s | peak RSS MiB | PSNR dB | gross error % | tile-seam jump excess | jump control | seam error ratio | visibility error % | occluder % | coverage % |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, (record, ev) in rows.items():
        faces = ev.get("faces", {})
        seams = ev.get("seams", {})
        print(f"| {name} | {record['measured_wall_seconds']:.1f} | {record.get('peak_rss_mib', 0):.0f} | {ev['psnr']:.2f} | "
              f"{100 * ev['gross_error_rate']:.2f} | {seams.get('jump_excess', 0):.4f} | {seams.get('control_excess', 0):.4f} | "
              f"{seams.get('seam_error_ratio', 0):.3f} | "
              f"{100 * faces.get('visibility_error_rate', 0):.3f} | {100 * faces.get('occluder_rate', 0):.3f} | {100 * ev['coverage']:.1f} |")



def tile_faces(record):
    return sum(n.get("stats", {}).get("faces", 0) for t in record["tiles"] for n in t.get("nodes", [])
               if n["node"] == "coarse_visibility")


def scale(binary, preset, grids, out, reuse):
    """The default pipeline on one tile size at several grids: what grows with the number of tiles."""
    rows = []
    for grid in grids:
        sdir = scene(binary, preset, out, tiles=grid)
        run_dir = os.path.join(out, f"scale_{preset}_{grid}")
        record_file = os.path.join(run_dir, "run.json")
        if reuse and os.path.exists(record_file):  # a finished run of an earlier bench: tabulated again
            with open(record_file) as f:
                record = json.load(f)
            record["measured_wall_seconds"] = record["wall_seconds"]
            print(f"scale {grid}: reusing {record_file}", file=sys.stderr)
        else:
            record = run(binary, os.path.join("pipelines", "utexgen.json"), sdir, run_dir)
        rows.append((grid, record))

    print(f"\n## scaling: synth --preset {preset} --tiles GRID, default pipeline and settings\n")
    # Border tiles are seen by fewer photos than inner ones, so the work per tile rises with the
    # share of inner tiles: the face-view pairs per tile say how much.
    print("| grid | tiles | photos | faces | face-view pairs per tile | wall s | wall s per tile | wall s per M pairs | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|---|---|")
    for grid, record in rows:
        tiles = len(record["tiles"])
        wall = record["measured_wall_seconds"]
        pairs = sum(n.get("stats", {}).get("pairs", 0) for t in record["tiles"] for n in t.get("nodes", [])
                    if n["node"] == "photo_consistency")
        print(f"| {grid} | {tiles} | {record.get('views', 0)} | {int(tile_faces(record))} | {pairs / tiles / 1e6:.2f} M | "
              f"{wall:.1f} | {wall / tiles:.2f} | {wall / max(pairs / 1e6, 1e-9):.2f} | {record.get('peak_rss_mib', 0):.0f} |")

    # Global nodes run once per scene; divided by the tiles too, so every row adds up to the
    # node seconds of the run per tile.
    print(f"\n## scaling: node seconds per tile (summed over the run, divided by its tiles)\n")
    print("| node | " + " | ".join(grid for grid, _ in rows) + " |")
    print("|---|" + "---|" * len(rows))
    tables = [(node_table(record), len(record["tiles"])) for _, record in rows]
    global_nodes = {n["node"] for _, record in rows for n in record.get("global_nodes", [])}
    for node in sorted(set().union(*(t for t, _ in tables))):
        label = node + (" (once per scene)" if node in global_nodes else "")
        cells = [f"{t[node][0] / tiles:.3f}" if node in t else "—" for t, tiles in tables]
        print(f"| {label} | " + " | ".join(cells) + " |")

    if len(rows) >= 2:
        (g0, r0), (g1, r1) = rows[-2], rows[-1]
        rss = 100 * (r1.get("peak_rss_mib", 0) / max(r0.get("peak_rss_mib", 1), 1) - 1)
        per_tile = [r["measured_wall_seconds"] / len(r["tiles"]) for r in (r0, r1)]
        print(f"\n{g0} -> {g1}: peak RSS {rss:+.1f} %, wall per tile {100 * (per_tile[1] / per_tile[0] - 1):+.1f} %")


def without_decode_photos(pipeline_file, out):
    """The pipeline with its DecodePhotos node taken out: its readers read the run's scene."""
    with open(pipeline_file) as f:
        pipeline = json.load(f)
    removed = [name for name, node in pipeline["nodes"].items() if node["type"] == "DecodePhotos"]
    for name in removed:
        del pipeline["nodes"][name]
    for node in pipeline["nodes"].values():
        for port, source in node.get("inputs", {}).items():
            if source.split(".")[0] in removed:
                node["inputs"][port] = "scene"
    path = os.path.join(out, "pipeline_without_decode_photos.json")
    with open(path, "w") as f:
        json.dump(pipeline, f, indent=2)
    return path


def same_tiles(a, b):
    """Whether two runs wrote the same tile files, byte for byte (faces.json carry timings; keys differ)."""
    def files(root):
        found = set()
        for folder, _, names in os.walk(os.path.join(root, "tiles")):
            for n in names:
                if not n.endswith(".json") and n != ".utexgen-key":
                    found.add(os.path.relpath(os.path.join(folder, n), root))
        return found
    fa, fb = files(a), files(b)
    return fa == fb and all(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False) for f in fa)


def interleaved_runs(variants, scene_dir, rounds, out_dir_of):
    """Runs each variant (name: (binary, pipeline)) `rounds` times, one after the other in turn,
    each in a fresh folder; returns each variant's run records."""
    records = {name: [] for name in variants}
    for _ in range(rounds):
        for name, (binary, pipeline) in variants.items():
            records[name].append(run(binary, pipeline, scene_dir, out_dir_of(name)))
    return records


def photos(binary, preset, out, rounds):
    """The default pipeline with and without DecodePhotos, one after the other, on JPEG and PNG photos."""
    default = os.path.join("pipelines", "utexgen.json")
    variants = {"decode once": default, "decode per tile": without_decode_photos(default, out)}
    print(f"\n## {preset}: photos decoded once (DecodePhotos) against decoded where tiles read them\n")
    print(f"Medians of {rounds} runs each, alternating; node seconds summed over tiles.\n")
    print("| photos | pipeline | wall s | peak RSS MiB | tile phase busy | DecodePhotos s | PhotoConsistency s | VertexAdjust s | Bake s | tiles identical |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for photo_format in ("jpg", "png"):
        scene_dir = scene(binary, preset, out, photo_format=photo_format)
        records = interleaved_runs({name: (binary, pipeline) for name, pipeline in variants.items()}, scene_dir, rounds,
                                   lambda name: os.path.join(out, f"photos_{preset}_{photo_format}_{name.replace(' ', '_')}"))
        identical = same_tiles(*(os.path.join(out, f"photos_{preset}_{photo_format}_{n.replace(' ', '_')}") for n in variants))
        walls = {}
        for name, rs in records.items():
            def median(f):
                return statistics.median(f(r) for r in rs)
            walls[name] = median(lambda r: r["measured_wall_seconds"])
            node = lambda key: median(lambda r: node_table(r).get(key, (0.0, 0))[0])
            print(f"| {photo_format} | {name} | {walls[name]:.1f} | {median(lambda r: r.get('peak_rss_mib', 0)):.0f} | "
                  f"{100 * median(lambda r: r.get('tile_phase', {}).get('busy_fraction', 0)):.0f} % | {node('decode_photos'):.2f} | "
                  f"{node('photo_consistency'):.2f} | {node('vertex_adjust'):.2f} | {node('bake'):.2f} | "
                  f"{'yes' if identical else 'NO'} |")
        print(f"| {photo_format} | ratio | {walls['decode once'] / walls['decode per tile']:.3f} | | | | | | | |")


def against(binary, preset, out, rounds, other_checkout):
    """This build's default pipeline against another checkout's build of it (its build/release),
    one after the other, on JPEG and PNG photos: wall, peak RSS and eval of each."""
    variants = {"other": (os.path.join(other_checkout, "build", "release", "bin", "utexgen"),
                          os.path.join(other_checkout, "pipelines", "utexgen.json")),
                "this": (binary, os.path.join("pipelines", "utexgen.json"))}
    print(f"\n## {preset}: this build against {other_checkout}\n")
    print(f"{rounds} runs of each, alternating, fresh folders; eval of each build's last run.\n")
    print("| photos | build | wall s | median | peak RSS MiB | PSNR dB | gross error % | tile-seam jump excess | jump control |")
    print("|---|---|---|---|---|---|---|---|---|")
    for photo_format in ("png", "jpg"):
        scene_dir = scene(binary, preset, out, photo_format=photo_format)
        out_dir = lambda name: os.path.join(out, f"against_{preset}_{photo_format}_{name}")
        records = interleaved_runs(variants, scene_dir, rounds, out_dir)
        walls = {name: [r["measured_wall_seconds"] for r in rs] for name, rs in records.items()}
        rss = {name: [r.get("peak_rss_mib", 0) for r in rs] for name, rs in records.items()}
        for name in variants:
            e = evaluate(binary, scene_dir, out_dir(name))
            seams = e.get("seams", {})
            print(f"| {photo_format} | {name} | {', '.join(f'{w:.1f}' for w in walls[name])} | "
                  f"{statistics.median(walls[name]):.1f} | {statistics.median(rss[name]):.0f} | {e['psnr']:.4f} | "
                  f"{100 * e['gross_error_rate']:.3f} | {seams.get('jump_excess', 0):.5f} | {seams.get('control_excess', 0):.5f} |")
        print(f"| {photo_format} | ratio | | {statistics.median(walls['this']) / statistics.median(walls['other']):.3f} | | | | | |")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--utexgen", required=True)
    parser.add_argument("--preset", default="medium")
    parser.add_argument("--out", default="out/bench")
    parser.add_argument("--scale", action="store_true", help="only the scaling tables (the default pipeline at several grids)")
    parser.add_argument("--scale-preset", default="large", help="the preset whose tile size --scale keeps")
    parser.add_argument("--grids", default="2x2,4x4,8x6", help="--scale: the tile grids, smallest first")
    parser.add_argument("--photos", action="store_true",
                        help="only the photo decoding table: the default pipeline with and without DecodePhotos, JPEG and PNG")
    parser.add_argument("--against", metavar="CHECKOUT",
                        help="only this build against another checkout's build/release, JPEG and PNG photos")
    parser.add_argument("--rounds", type=int, default=3, help="--photos, --against: runs of each per photo format")
    parser.add_argument("--reuse", action="store_true",
                        help="--scale: tabulate a grid's finished run from an earlier bench instead of running it again")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.photos:
        photos(args.utexgen, args.preset, args.out, args.rounds)
        return
    if args.against:
        against(args.utexgen, args.preset, args.out, args.rounds, args.against)
        return
    if args.scale:
        scale(args.utexgen, args.scale_preset, [g for g in args.grids.split(",") if g], args.out, args.reuse)
        return
    compare(args.utexgen, args.preset, args.out)


if __name__ == "__main__":
    main()
