"""The goal filter against hand-computed values (plain-float arithmetic, written out)."""
import math

import numpy as np
import pytest

from intent_inference.filter import angle_observation, click_terms, FilterParams, \
    GoalFilter, likelihood, predict, PROFILES, select_goal, transition_matrix

# Three goals observed at angles 0, pi/2, pi and path lengths 5, 10, 20 m, profile boir
# (w_phi 0.6, w_L 0.4, L_norm 25 m, Delta 0.2). Each likelihood is
# exp(-(phi/pi)/0.6) * exp(-(L/25)/0.4): exp(-0.4) = 0.60653..., exp(-5/6 - 1) = 0.15988...,
# exp(-5/3 - 2) = 0.025562.... Each posterior is lik_i * (T @ b)_i, normalised, from b = 1/3.
PHI = [0.0, math.pi / 2, math.pi]
LENGTHS = [5.0, 10.0, 20.0]
LIKELIHOOD = [0.6065306597126334, 0.1598797460796939, 0.0255615332065074]
AFTER_ONE = [0.7658486744863391, 0.2018755188243218, 0.03227580668933904]
AFTER_THREE = [0.9391102036631179, 0.05520325434552753, 0.005686541991354465]
# The same with a click on goal 2 at t = 0 and updates at t = 0, 0.25, 0.5 s: the clicked
# goal's term is 0.95 - 0.06 t, the others (1 - that) / 2.
CLICKED_AFTER_ONE = [0.34903244123126675, 0.09200395261810752, 0.5589636061506258]
CLICKED_AFTER_THREE = [0.3888407478005096, 0.03886144481791183, 0.5722978073815786]
GOALS = [(10.0, 0.0), (0.0, 10.0), (-10.0, 0.0)]


def test_likelihood_matches_hand_values():
    assert likelihood(PHI, LENGTHS, PROFILES['boir']) == pytest.approx(LIKELIHOOD, abs=1e-12)


def test_posterior_after_one_and_three_updates():
    f = GoalFilter(GOALS, PROFILES['boir'])
    assert f.estimate == -1
    assert f.update(PHI, LENGTHS, 0.0) == pytest.approx(AFTER_ONE, abs=1e-9)
    f.update(PHI, LENGTHS, 0.25)
    assert f.update(PHI, LENGTHS, 0.5) == pytest.approx(AFTER_THREE, abs=1e-9)
    assert f.estimate == 0


def test_posterior_with_a_click():
    f = GoalFilter(GOALS, PROFILES['boir'])
    assert f.click(-9.0, 1.0, 0.0) == 2
    assert f.update(PHI, LENGTHS, 0.0) == pytest.approx(CLICKED_AFTER_ONE, abs=1e-9)
    assert f.estimate == 2
    f.update(PHI, LENGTHS, 0.25)
    assert f.update(PHI, LENGTHS, 0.5) == pytest.approx(CLICKED_AFTER_THREE, abs=1e-9)


def test_transition_matrix_rows_sum_to_one_and_predict_matches():
    for n in (1, 2, 3, 10, 1000):
        t = transition_matrix(n, 0.2)
        assert np.allclose(t.sum(axis=1), 1.0)
        b = np.random.default_rng(n).random(n)
        b /= b.sum()
        assert predict(b, 0.2) == pytest.approx(t @ b, abs=1e-15)
    assert transition_matrix(3, 0.2)[0].tolist() == pytest.approx([0.8, 0.1, 0.1])


def test_click_selection_and_rejection():
    assert select_goal(9.0, 3.0, GOALS, 4.0) == 0
    assert select_goal(0.0, 0.0, GOALS, 4.0) is None       # 10 m from every goal
    assert select_goal(5.0, 5.0, GOALS, 8.0) in (0, 1)
    f = GoalFilter(GOALS)
    assert f.click(0.0, 0.0, 1.0) is None
    assert f.clicked is None
    with pytest.raises(ValueError, match='finite'):
        f.click(float('nan'), 0.0, 1.0)


def test_click_decay_over_the_window():
    p = PROFILES['boir']
    at = {t: click_terms(3, 1, 10.0, t, p) for t in (9.99, 10.0, 15.0, 20.0, 20.01)}
    assert at[9.99] is None                          # outside the window: no click term
    assert at[10.0].tolist() == pytest.approx([0.025, 0.95, 0.025])
    assert at[15.0].tolist() == pytest.approx([0.175, 0.65, 0.175])   # halfway: (A + tB) / 2
    assert at[20.0].tolist() == pytest.approx([0.325, 0.35, 0.325])   # tB at t_c + w
    assert at[20.01] is None


def test_second_click_restarts_the_window():
    f = GoalFilter(GOALS)
    f.click(10.0, 0.0, 0.0)
    f.click(0.0, 9.0, 8.0)
    assert (f.clicked, f.t_click) == (1, 8.0)
    h = click_terms(3, f.clicked, f.t_click, 12.0, f.params)
    assert h[1] == pytest.approx(0.95 - 0.06 * 4)


def test_single_goal_and_a_thousand_goals():
    one = GoalFilter([(1.0, 1.0)])
    assert one.update([0.3], [4.0], 0.0).tolist() == [1.0]
    assert one.estimate == 0
    rng = np.random.default_rng(0)
    goals = rng.uniform(-50, 50, (1000, 2))
    many = GoalFilter(goals)
    phi = angle_observation(0.0, 0.0, 0.0, goals)
    lengths = np.hypot(goals[:, 0], goals[:, 1])
    for k in range(20):
        belief = many.update(phi, lengths, 0.25 * k)
    assert belief.sum() == pytest.approx(1.0)
    assert (belief >= many.params.floor * 0.999).all()
    best = np.argmax(np.exp(-phi / np.pi / 0.6 - lengths / 25 / 0.4))
    assert many.estimate == best


def steps_to_recover(floor):
    """Updates needed for goal 1 to win back after 200 updates of evidence against it."""
    f = GoalFilter(GOALS, FilterParams(delta=0.0, floor=floor))
    for k in range(200):
        f.update([0.0, math.pi, math.pi], [1.0, 80.0, 80.0], k)
    for steps in range(1, 50):
        f.update([math.pi, 0.0, math.pi], [80.0, 1.0, 80.0], 200 + steps)
        if f.estimate == 1:
            return steps, f
    return None, f


def test_floor_keeps_a_goal_recoverable():
    steps, _ = steps_to_recover(1e-4)
    assert steps is not None
    # Without a floor (and without transitions) the belief underflows to 0 for good.
    steps, f = steps_to_recover(0.0)
    assert steps is None and f.belief[1] == 0.0


def test_angle_observation():
    phi = angle_observation(0.0, 0.0, math.pi / 2, [(0, 5), (5, 0), (0, -5), (-1, -0.001)])
    assert phi == pytest.approx([0.0, math.pi / 2, math.pi, math.pi / 2 + math.atan(0.001)],
                                abs=1e-9)
    assert (phi >= 0).all() and (phi <= math.pi).all()


def test_mixture_form_and_profiles():
    p = FilterParams(likelihood='mixture')
    expected = [0.6 * math.exp(-a / math.pi) + 0.4 * math.exp(-b / 25)
                for a, b in zip(PHI, LENGTHS)]
    assert likelihood(PHI, LENGTHS, p) == pytest.approx(expected, abs=1e-12)
    assert (PROFILES['thesis'].w_phi, PROFILES['thesis'].w_l) == (0.65, 0.35)
    assert PROFILES['boir'].rate == 4.0


def test_w_phi_zero_leaves_the_angle_out():
    heading_at_a, heading_at_c = [0.0, 1.5, 3.0], [3.0, 1.5, 0.0]
    for form in ('product', 'mixture'):
        p = FilterParams(likelihood=form, w_phi=0.0)
        assert likelihood(heading_at_a, LENGTHS, p) == pytest.approx(
            likelihood(heading_at_c, LENGTHS, p))
        with_angle = FilterParams(likelihood=form)
        assert likelihood(heading_at_a, LENGTHS, with_angle)[0] > \
            likelihood(heading_at_c, LENGTHS, with_angle)[0]
    beliefs = []
    for phi in (heading_at_a, heading_at_c):
        f = GoalFilter(GOALS, FilterParams(w_phi=0.0, w_l=0.0, beta=1.0))
        f.update(phi, [5.0, 5.0, 5.0], 0.0)
        beliefs.append(f.update(phi, [4.0, 5.0, 5.5], 0.25))
    assert beliefs[0] == pytest.approx(beliefs[1])
    assert beliefs[0][0] > beliefs[0][1] > beliefs[0][2]


def test_bad_parameters_and_inputs_are_refused():
    with pytest.raises(ValueError, match='delta must be in'):
        FilterParams(delta=1.0)
    with pytest.raises(ValueError, match='likelihood must be one of'):
        FilterParams(likelihood='sum')
    with pytest.raises(ValueError, match='w_phi must be >= 0'):
        FilterParams(w_phi=-0.1)
    with pytest.raises(ValueError, match='needs w_phi or w_l above 0'):
        FilterParams(likelihood='mixture', w_phi=0.0, w_l=0.0)
    with pytest.raises(ValueError, match='non-empty'):
        GoalFilter(np.zeros((0, 2)))
    f = GoalFilter(GOALS)
    with pytest.raises(ValueError, match='expected 3 angles'):
        f.update([0.0], [1.0], 0.0)
    with pytest.raises(ValueError, match='finite'):
        f.update([0.0, 0.0, float('nan')], [1.0, 1.0, 1.0], 0.0)
