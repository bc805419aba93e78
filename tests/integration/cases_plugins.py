"""Issue 28: resbed as an installed package and its plugins, as a user
would use them. One case, because building against the package is the
expensive part: install resbed into a temporary prefix, build
examples/cpp_plugin/ and the bad plugins of tests/fixtures/plugins/
against the *installed* package (CMAKE_PREFIX_PATH = the prefix, nothing
from the source tree), run the example's scenario with the installed
programs over Cyclone (multi-process) and inproc and require equal digests,
then check each bad plugin's exit 2 and message.
"""
import hashlib
import os
import shutil
import subprocess

from mp_support import BIN, ROOT, TMP, case, fail, summary

DIGESTS = ("trace_digest", "true_state_digest", "attack_log_digest")


def sh(cmd, what, cwd=None):
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        fail("%s failed (%d): %s\n%s%s" % (what, proc.returncode, " ".join(cmd), proc.stdout[-3000:], proc.stderr[-3000:]))
    return proc


def cmake_project(source, build, prefix):
    launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache") else []
    sh(["cmake", "-S", source, "-B", build, "-DCMAKE_PREFIX_PATH=" + prefix, "-DCMAKE_BUILD_TYPE=RelWithDebInfo"] + launcher,
       "configuring " + source)
    sh(["cmake", "--build", build, "-j2"], "building " + source)


def expect_refused(cmd, needle, what):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 2 or needle not in proc.stderr:
        fail("%s: expected exit 2 with %r, got %d: %s" % (what, needle, proc.returncode, proc.stderr[-2000:]))


@case(timeout=900, cost=35)
def cpp_plugin_example():
    work = os.path.join(TMP, "cpp_plugin_example")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    prefix = os.path.join(work, "prefix")
    sh(["cmake", "--install", os.path.dirname(os.path.abspath(BIN)), "--prefix", prefix], "cmake --install")
    for needed in ("include/resbed/registry.hpp", "include/resbed/version.hpp", "lib/libresbed_core.so",
                   "lib/cmake/resbed/resbedConfig.cmake", "lib/cmake/resbed/resbedConfigVersion.cmake", "bin/resbed"):
        if not os.path.exists(os.path.join(prefix, needed)):
            fail("the installed package lacks " + needed)

    # The example, copied away from the source tree, built into build/ beside its scenario.
    example = os.path.join(work, "cpp_plugin")
    shutil.copytree(os.path.join(ROOT, "examples", "cpp_plugin"), example)
    cmake_project(example, os.path.join(example, "build"), prefix)
    plugin = os.path.join(example, "build", "libresbed_example_kinds.so")
    scenario = os.path.join(example, "median_under_ramp.yaml")
    resbed = os.path.join(prefix, "bin", "resbed")

    version = sh([resbed, "--version"], "resbed --version").stdout
    if not version.startswith("resbed ") or "commit " not in version:
        fail("resbed --version: " + version)
    kinds = sh([resbed, "kinds", "--plugin", plugin], "resbed kinds --plugin").stdout
    for line in ("median_consensus [from plugin " + plugin + "]", "stealthy_ramp [from plugin " + plugin + "]"):
        if line not in kinds:
            fail("resbed kinds lacks %r:\n%s" % (line, kinds))

    runs = {}
    for transport in ("inproc", "cyclone"):
        out = os.path.join(work, "run-" + transport)
        sh([resbed, "run", scenario, "--transport", transport, "--out", out, "--quiet"], "run over " + transport)
        runs[transport] = summary(out)
    a, b = runs["inproc"], runs["cyclone"]
    if any(a[k] != b[k] for k in DIGESTS):
        fail("digests differ: inproc %s, cyclone %s" % ({k: a[k] for k in DIGESTS}, {k: b[k] for k in DIGESTS}))
    with open(plugin, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    if b["plugins"] != [{"name": "resbed_example_kinds", "path": os.path.realpath(plugin), "sha256": sha}]:
        fail("summary.json plugins: %s" % b["plugins"])
    if b["provenance"]["release"] == "" or "commit" not in b["provenance"]:
        fail("summary.json provenance: %s" % b["provenance"])
    ramp = [x for x in b["attacks"] if x["name"] == "ramp"]
    if not ramp or ramp[0]["kind"] != "stealthy_ramp" or ramp[0]["altered"] == 0:
        fail("the ramp did not act: %s" % b["attacks"])

    # Bad plugins, each refused before anything starts, naming the plugin.
    bad = os.path.join(work, "bad")
    shutil.copytree(os.path.join(ROOT, "tests", "fixtures", "plugins"), bad)
    cmake_project(bad, os.path.join(bad, "build"), prefix)
    missing = os.path.join(work, "missing_plugin.yaml")
    with open(scenario) as f:
        text = f.read().replace("plugins: [build/libresbed_example_kinds.so]", "plugins: [build/libnope.so]")
    with open(missing, "w") as f:
        f.write(text)
    expect_refused([resbed, "run", missing, "--transport", "inproc", "--quiet"],
                   "missing_plugin.yaml:10: plugins[0]: plugin '%s': no such file" % os.path.join(work, "build/libnope.so"),
                   "a missing plugin")
    expect_refused([resbed, "kinds", "--plugin", os.path.join(prefix, "lib", "libresbed_core.so")],
                   "not a resbed plugin (it exports no resbed_plugin_entry", "a library that is no plugin")
    expect_refused([resbed, "kinds", "--plugin", os.path.join(bad, "build", "libwrong_abi.so")],
                   "libwrong_abi.so': built for plugin ABI version 999, this resbed loads version 1", "another ABI")
    expect_refused([resbed, "kinds", "--plugin", os.path.join(bad, "build", "libtaken_kind.so")],
                   "libtaken_kind.so': agent kind 'luenberger' registered twice (first by built-in)", "a taken kind name")
    expect_refused([resbed, "kinds", "--plugin", os.path.join(work, "nope.so")],
                   "--plugin: plugin '%s': no such file" % os.path.join(work, "nope.so"), "a missing --plugin")
    print("OK: installed package, example plugin over inproc and cyclone with equal digests, five refusals")
