"""The test lanes (tests/lanes.py) and the tool that measures them (tools/slow_tests.py):
node ids read from a junit file, the slowest chosen within a budget, a later run's
modules replacing an earlier run's figures, and a module not measured yet put in the
slow lane when it drives a tool."""

from __future__ import annotations

import sys

import lanes
import pytest
from colc_testing import ROOT

sys.path.insert(0, str(ROOT / "tools"))
import slow_tests  # noqa: E402

JUNIT = """\
<testsuites><testsuite name="pytest">
<testcase classname="tests.test_cli" name="test_help" time="0.5"/>
<testcase classname="tests.sim.test_sim_cli" name="test_run[a]" time="2.0"/>
<testcase classname="tests.sim.test_sim_cli" name="test_run[b]" time="3.0"/>
<testcase classname="tests.mqtt.test_esp_host.TestTls" name="test_refused[x]" time="7.0"/>
<testcase classname="" name="tests/test_broken.py" time="0.1"/>
</testsuite></testsuites>
"""


def test_a_junit_file_gives_node_ids_with_their_class_and_without_parameters(tmp_path):
    junit = tmp_path / "run.xml"
    junit.write_text(JUNIT)
    assert slow_tests.durations(junit) == ({
        "test_cli.py::test_help": 0.5,
        "sim/test_sim_cli.py::test_run": 5.0,          # its parametrisations added up
        "mqtt/test_esp_host.py::TestTls::test_refused": 7.0,
    }, {})


def test_a_modules_first_long_set_up_is_the_modules(tmp_path):
    junit = tmp_path / "run.xml"
    junit.write_text(
        '<testsuite><testcase classname="tests.test_same" name="test_0" time="0.1"/>'
        '<testcase classname="tests.test_same" name="test_a[1]" time="30.5">'
        '<properties><property name="setup" value="30.0"/></properties></testcase>'
        '<testcase classname="tests.test_same" name="test_a[2]" time="0.5"/>'
        '<testcase classname="tests.test_same" name="test_b" time="0.2"/>'
        '<testcase classname="tests.test_other" name="test_c" time="2.0"/></testsuite>')
    times, setups = slow_tests.durations(junit)
    assert times == {"test_same.py::test_0": 0.1, "test_same.py::test_a": 1.0,
                     "test_same.py::test_b": 0.2, "test_other.py::test_c": 2.0}
    assert setups == {"test_same.py": 30.0}
    # leaving out test_a alone would keep the 30 s set-up in the fast lane (for
    # test_b): the module goes whole
    assert slow_tests.choose(times, 5.0, setups) == ["test_same.py::test_0",
                                                     "test_same.py::test_a",
                                                     "test_same.py::test_b"]
    assert slow_tests.fast_lane_seconds(times, setups, {"test_same.py::test_a"}) == \
        pytest.approx(32.3)


def test_the_slowest_are_chosen_until_the_rest_fits_the_budget():
    times = {"a.py::t": 10.0, "b.py::t": 1.0, "c.py::t": 5.0, "d.py::t": 0.5}
    assert slow_tests.choose(times, 7.0) == ["a.py::t"]
    assert slow_tests.choose(times, 2.0) == ["a.py::t", "c.py::t"]
    assert slow_tests.choose(times, 100.0) == []


def test_a_later_run_measures_its_modules_anew(tmp_path, monkeypatch):
    whole, new = tmp_path / "run.xml", tmp_path / "new.xml"
    whole.write_text(JUNIT)
    new.write_text('<testsuite><testcase classname="tests.sim.test_sim_cli" name="test_run"'
                   ' time="0.2"/><testcase classname="tests.test_new" name="test_it"'
                   ' time="9.0"/></testsuite>')
    written = tmp_path / "slow_tests.txt"
    monkeypatch.setattr(slow_tests, "OUTPUT", written)
    assert slow_tests.main([str(whole), str(new), "--budget", "1"]) == 0
    monkeypatch.setattr(lanes, "SLOW_LIST", written)
    slow, measured = lanes.slow_tests()
    # test_sim_cli's 5 s of the whole run are replaced by the new run's 0.2 s
    assert slow == {"test_new.py::test_it", "mqtt/test_esp_host.py::TestTls::test_refused"}
    assert measured == {"test_cli.py", "sim/test_sim_cli.py", "mqtt/test_esp_host.py",
                        "test_new.py"}


def test_an_unmeasured_module_is_slow_when_it_drives_a_tool():
    slow, measured = {"a.py::test_x"}, {"a.py", "b.py"}
    assert lanes.is_slow("a.py::test_x", set(), slow, measured)
    assert not lanes.is_slow("b.py::test_y", {"toolchain"}, slow, measured)   # measured fast
    assert lanes.is_slow("new.py::test_z", {"network"}, slow, measured)
    assert not lanes.is_slow("new.py::test_z", set(), slow, measured)        # pure Python
    # a list without [measured] (the old format) guesses for no module
    assert not lanes.is_slow("new.py::test_z", {"network"}, slow, set())
    # mypy is slow whatever a run with a warm cache measured
    assert lanes.is_slow("architecture/test_types.py::test_mypy_finds_no_error", set(),
                         set(), {"architecture/test_types.py"})


def test_the_slow_list_reads_the_old_format_as_slow_tests_only(tmp_path, monkeypatch):
    written = tmp_path / "slow_tests.txt"
    written.write_text("# a comment\na.py::test_x\n\nb/test_y.py::test_z\n")
    monkeypatch.setattr(lanes, "SLOW_LIST", written)
    assert lanes.slow_tests() == ({"a.py::test_x", "b/test_y.py::test_z"}, set())


def test_the_lanes_of_a_module_come_from_its_path_or_its_folder():
    assert lanes.lanes_of(lanes.HERE / "mqtt" / "test_esp_host.py") >= {"toolchain", "network",
                                                                        "realtime"}
    assert lanes.lanes_of(lanes.HERE / "test_lanes.py") == set()


def test_add_places_the_modules_of_a_run_and_keeps_the_rest(tmp_path, monkeypatch):
    written = tmp_path / "slow_tests.txt"
    written.write_text("[slow]\na.py::test_x\nb.py::test_y\n[measured]\na.py\nb.py\n")
    new = tmp_path / "new.xml"
    new.write_text('<testsuite><testcase classname="tests.b" name="test_y" time="0.1"/>'
                   '<testcase classname="tests.test_n" name="test_slow[1]" time="1.5"/>'
                   '<testcase classname="tests.test_n" name="test_slow[2]" time="1.5"/>'
                   '<testcase classname="tests.test_n" name="test_quick" time="0.2"/>'
                   '</testsuite>')
    monkeypatch.setattr(slow_tests, "OUTPUT", written)
    assert slow_tests.main(["--add", "2", str(new)]) == 0
    monkeypatch.setattr(lanes, "SLOW_LIST", written)
    # b.py is not a test_ module: its figures do not count; test_n's parametrisations
    # add up to 3 s
    assert lanes.slow_tests() == ({"a.py::test_x", "b.py::test_y", "test_n.py::test_slow"},
                                  {"a.py", "b.py", "test_n.py"})
