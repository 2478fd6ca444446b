"""The numbers behind scripts/seam_bench: the default pipeline on a tiled synth scene and on the same
scene untiled (one tile holding the whole truth mesh, same photos and cameras), both scored by
`utexgen eval` on the same tile border lines. A trace of the tiling is what the tiled run shows at
a border beyond what the untiled run shows on the same line."""
import argparse
import json
import os
import shutil
import subprocess
import sys


def utexgen(binary, *args):
    result = subprocess.run([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"utexgen {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-3000:]}")


def tiled_scene(binary, preset, seed, out):
    path = os.path.join(out, f"scene_{preset}_{seed}")
    if not os.path.exists(os.path.join(path, "scene.json")):
        utexgen(binary, "synth", "--preset", preset, "--seed", str(seed), "--out", path)
    return path


def untiled_scene(tiled):
    """One tile over the whole truth mesh; the photos, cameras and truth are the tiled scene's."""
    path = tiled + "_untiled"
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(os.path.join(path, "tiles"))
    for name in ("colmap", "images", "truth", "scene.json"):
        os.symlink(os.path.abspath(os.path.join(tiled, name)), os.path.join(path, name))
    shutil.copyfile(os.path.join(tiled, "truth", "mesh.ply"), os.path.join(path, "tiles", "whole.ply"))
    with open(os.path.join(tiled, "tiles.json")) as f:
        boxes = [t["box"] for t in json.load(f)["tiles"]]
    box = {"min": [min(b["min"][i] for b in boxes) for i in range(3)],
           "max": [max(b["max"][i] for b in boxes) for i in range(3)]}
    with open(os.path.join(path, "tiles.json"), "w") as f:
        json.dump({"tiles": [{"id": "whole", "mesh": "tiles/whole.ply", "box": box}]}, f)
    return path


def run_and_score(binary, pipeline, scene_dir, out_dir, extra):
    shutil.rmtree(out_dir, ignore_errors=True)
    utexgen(binary, "run", pipeline, "--scene", scene_dir, "--out", out_dir, "--progress", "none", "--no-report", *extra)
    utexgen(binary, "eval", "--scene", scene_dir, "--result", out_dir)
    with open(os.path.join(out_dir, "eval", "eval.json")) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--utexgen", required=True)
    parser.add_argument("--pipeline", required=True)
    parser.add_argument("--preset", default="small")
    parser.add_argument("--seeds", default="1,2")
    parser.add_argument("--out", required=True)
    parser.add_argument("--set", action="append", default=[], help="NODE.PARAM=VALUE for both runs")
    parser.add_argument("--min-pairs", type=int, default=1000, help="borders with fewer pixel pairs are not listed")
    args = parser.parse_args()
    extra = [a for s in args.set for a in ("--set", s)]

    print("| scene | run | PSNR dB | gross % | jump excess | control | per border: jump excess (tiled / untiled) |")
    print("|---|---|---|---|---|---|---|")
    for seed in [int(s) for s in args.seeds.split(",")]:
        tiled = tiled_scene(args.utexgen, args.preset, seed, args.out)
        untiled = untiled_scene(tiled)
        name = f"{args.preset} seed {seed}"
        results = {}
        for label, scene_dir in (("tiled", tiled), ("untiled", untiled)):
            results[label] = run_and_score(args.utexgen, args.pipeline, scene_dir,
                                           os.path.join(args.out, f"run_{args.preset}_{seed}_{label}"), extra)
        untiled_borders = {tuple(b["cells"]): b for b in results["untiled"]["seams"]["borders"]}
        for label, e in results.items():
            s = e["seams"]
            borders = ""
            if label == "tiled":
                borders = " ".join(
                    f"{b['cells'][0]}–{b['cells'][1]}: {b['jump_excess']:.4f} / "
                    f"{untiled_borders[tuple(b['cells'])]['jump_excess']:.4f}"
                    for b in s["borders"] if b["pairs"] >= args.min_pairs and tuple(b["cells"]) in untiled_borders)
            print(f"| {name} | {label} | {e['psnr']:.3f} | {100 * e['gross_error_rate']:.2f} | "
                  f"{s['jump_excess']:.5f} | {s['control_excess']:.5f} | {borders} |", flush=True)


if __name__ == "__main__":
    main()
