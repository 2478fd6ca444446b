#!/usr/bin/env python3
"""The tileset of a run in CesiumJS, in headless Chromium: every content the tileset names is drawn
at some screen-space error, none fails to load, and the page logs no error.
  cesium_tileset_test.py UTEXGEN SOURCE_DIR WORK_DIR CESIUM_DIR
Exits 77 (ctest's SKIP_RETURN_CODE) when CesiumJS (npm's cesium package, which CI does not have:
scripts/setup --with-cesium installs it) or chromium is not there.
"""
import functools
import http.server
import json
import os
import shutil
import subprocess
import sys
import threading

SKIP = 77


def main():
    utexgen, source, work, cesium = (os.path.abspath(a) for a in sys.argv[1:5])
    cesium_build = os.path.join(cesium, 'Build', 'Cesium')
    if not os.path.isfile(os.path.join(cesium_build, 'Cesium.js')):
        print(f'CesiumJS is not installed at {cesium} (scripts/setup --with-cesium): skipped')
        return SKIP
    if shutil.which('chromium') is None:
        print('chromium is not installed: skipped')
        return SKIP
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene, out = os.path.join(work, 'scene'), os.path.join(work, 'out')
    for args in (['synth', '--preset', 'tiny', '--seed', '7', '--out', scene],
                 ['run', os.path.join(source, 'pipelines', 'ci.json'), '--scene', scene, '--out', out,
                  '--progress', 'none', '--no-report']):
        done = subprocess.run([utexgen] + args, capture_output=True, text=True)
        if done.returncode != 0:
            print(f'utexgen {args[0]} failed:\n{done.stdout}{done.stderr}')
            return 1
    site = os.path.join(work, 'site')
    os.makedirs(site)
    os.symlink(cesium_build, os.path.join(site, 'Cesium'))
    os.symlink(os.path.join(out, '3dtiles'), os.path.join(site, '3dtiles'))
    shutil.copy(os.path.join(source, 'tests', 'viewer', 'cesium_tileset.html'), os.path.join(site, 'index.html'))

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass
    handler = functools.partial(Quiet, directory=site)
    server = http.server.ThreadingHTTPServer(('127.0.0.1', 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f'http://127.0.0.1:{server.server_address[1]}/index.html'
    profile = os.path.join(work, 'profile')
    browser = subprocess.run(
        ['chromium', '--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
         '--disable-default-apps', '--enable-logging=stderr', '--v=0', f'--user-data-dir={profile}',
         '--window-size=800,600', '--virtual-time-budget=240000', '--dump-dom', url],
        capture_output=True, text=True, timeout=600)
    server.shutdown()
    dom = browser.stdout
    start, end = dom.find('<pre id="status">'), dom.find('</pre>')
    if start < 0 or end < 0:
        print(f'no status in the page:\n{dom[:2000]}\n{browser.stderr[-4000:]}')
        return 1
    import html
    text = html.unescape(dom[start + len('<pre id="status">'):end])
    try:
        status = json.loads(text)
    except json.JSONDecodeError:
        print(f'the page did not finish: {text}\n{browser.stderr[-4000:]}')
        return 1

    uris = []

    def walk(node):
        uris.append(node['content']['uri'])
        for child in node.get('children', []):
            walk(child)
    walk(json.load(open(os.path.join(out, '3dtiles', 'tileset.json')))['root'])
    def named(urls):
        return {u.split('/3dtiles/', 1)[1].split('?')[0] for u in urls if '/3dtiles/' in u}
    problems = []
    if status['state'] != 'done':
        problems.append(f"the page stopped at '{status['state']}'")
    for label, key in (('drawn', 'visible'), ('loaded', 'loaded')):
        missing = sorted(set(uris) - named(status[key]))
        if missing:
            problems.append(f'{len(missing)} of {len(uris)} contents never {label}: {missing}')
    if status['failed']:
        problems.append(f"failed contents: {status['failed']}")
    if status['errors']:
        problems.append(f"console errors: {status['errors']}")
    console_errors = [l for l in browser.stderr.splitlines() if 'CONSOLE' in l and ('Error' in l or 'error' in l)]
    if console_errors:
        problems.append(f'chromium logged: {console_errors[:5]}')
    if problems:
        print('\n'.join(problems))
        return 1
    print(f'all {len(uris)} contents drawn and loaded in CesiumJS, no console error')
    return 0


if __name__ == '__main__':
    sys.exit(main())
