#!/usr/bin/env python3
"""Validates every scene file of the repository against docs/scene.schema.json with an independent validator
(python3-jsonschema, Draft 2020-12): assets/, bench/scenes/, the GUI tests' scene, the lessons' inline scenes,
every lesson step's scene as `fluorosim-cli lesson --export-scenes` writes it and, given fluorosim_bench, the
Table 1 scenes of `fluorosim_bench --export-scenes` (together the golden scenes of scripts/golden.sh), and the
example of docs/scene-format.md. Also checks that the validator refuses a few scenes the parser refuses, so a schema that
accepts everything fails. Exit 0: all valid; 1: a failure; 77: python3-jsonschema is not installed (skipped).
Usage: scripts/validate_scenes.py ROOT FLUOROSIM_CLI [FLUOROSIM_BENCH]"""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    print('validate_scenes.py: python3-jsonschema is not installed (apt-get install python3-jsonschema): skipped')
    sys.exit(77)


def scenes(root, cli, bench, tmp):
    """(name, scene) pairs."""
    files = glob.glob(os.path.join(root, 'assets', '*.json')) + glob.glob(os.path.join(root, 'bench', 'scenes', '*.json'))
    files.append(os.path.join(root, 'tests', 'app', 'gui', 'screenshot_scene.json'))
    for f in sorted(files):
        yield os.path.relpath(f, root), json.load(open(f))
    for f in sorted(glob.glob(os.path.join(root, 'lessons', '*.json'))):
        lesson = json.load(open(f))
        if 'scene' in lesson:
            yield os.path.relpath(f, root) + ' (scene)', lesson['scene']
    out = os.path.join(tmp, 'lessons')
    subprocess.run([cli, 'lesson', '--all', '--lessons-dir', os.path.join(root, 'lessons'), '--export-scenes', out],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    steps = sorted(glob.glob(os.path.join(out, '*', 'step*.json')))
    if not steps:
        raise SystemExit('validate_scenes.py: lesson --export-scenes wrote no scenes')
    for f in steps:
        yield 'lesson ' + os.path.relpath(f, out), json.load(open(f))
    if bench and os.path.exists(bench):
        out = os.path.join(tmp, 'bench')
        subprocess.run([bench, '--export-scenes', out, '--counts', '5000,50000'], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        for f in sorted(glob.glob(os.path.join(out, '*.json'))):
            yield 'bench ' + os.path.basename(f), json.load(open(f))
    else:
        print('validate_scenes.py: fluorosim_bench not built: its Table 1 scenes not checked')
    doc = open(os.path.join(root, 'docs', 'scene-format.md')).read()
    yield 'docs/scene-format.md (first example)', json.loads(re.search(r'```json\n(.*?)```', doc, re.S).group(1))


# Scenes the parser refuses (each names the rule the schema must state too).
BAD = {
    'an unknown top-level key': {'imgae': {}},
    'a sphere without radius_um': {'specimens': [{'geometry': {'type': 'sphere'}}]},
    'ni0 with the gaussian model': {'psf': {'model': 'gaussian', 'ni0': 1.5}},
    'qe above 1': {'camera': {'qe': 1.5}},
    'both z_um and stack_um': {'focus': {'z_um': 0, 'stack_um': [0, 1, 0.5]}},
    'a per-um3 density on the surface': {'specimens': [{'geometry': {'type': 'sphere', 'radius_um': 1},
                                                        'labeling': {'density_per_um3': 5}}]},
    'a measured PSF with a model key': {'psf': {'file': 'a.tif', 'model': 'gaussian'}},
    'a width of 0': {'image': {'width': 0}},
    'a GL key in an excitation that follows a gaussian emission': {
        'psf': {'model': 'confocal', 'emission': {'model': 'gaussian'}, 'excitation': {'ni0': 1.5}}},
    'an unknown geometry type': {'specimens': [{'geometry': {'type': 'cube', 'size_um': [1, 1, 1]}}]},
}


def main():
    root, cli = sys.argv[1], sys.argv[2]
    bench = sys.argv[3] if len(sys.argv) > 3 else ''

    schema = json.load(open(os.path.join(root, 'docs', 'scene.schema.json')))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failures, count = 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, scene in scenes(root, cli, bench, tmp):
            count += 1
            for e in validator.iter_errors(scene):
                print(f'{name}: {"/".join(str(p) for p in e.absolute_path)}: {e.message}')
                failures += 1
    for what, scene in BAD.items():
        if validator.is_valid(scene):
            print(f'the schema accepts {what}: {json.dumps(scene)}')
            failures += 1
    print(f'validate_scenes.py: {count} scenes, {len(BAD)} refusals checked, {failures} failures')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
