"""The generated validation maps are valid scenarios whose goals can all be reached."""
import numpy as np

from teleop_common.distance_field import DistanceFields, FieldConfig, PlanningGrid
from teleop_common.scenario import load_scenario
from teleop_sessions.unseen import write_scenarios


def test_generated_maps_are_usable_and_differ_by_seed(tmp_path):
    paths = write_scenarios(str(tmp_path), [101, 102])
    assert len(paths) == 8
    worlds = {}
    for path in paths:
        scenario = load_scenario(path)
        grid = scenario.world.rasterise(0.05)
        cfg = FieldConfig()
        planning = PlanningGrid(grid, cfg)
        goals = np.array([g[1:] for g in scenario.goals])
        fields = DistanceFields.build(grid, goals, cfg, planning)
        assert fields.unreachable == [], path
        start = fields.lookup(*scenario.start[:2])
        assert (start < cfg.unreachable_length).all(), path
        worlds.setdefault(scenario.name.split('-')[0], grid.data.tobytes())
    assert len(set(worlds.values())) == 4          # two kinds x two seeds, all different
