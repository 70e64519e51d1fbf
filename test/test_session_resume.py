"""session_tool resume --when: started beside the nodes, it waits for the file that says
they are up, then for the simulator, and names whichever it did not get; a session stopped
while it starts ends it quietly."""
import pytest
import rclpy

from teleop_sessions.session_tool import resume


def test_resume_waits_for_its_file_and_then_for_the_simulator(tmp_path):
    ready = tmp_path / 'ready'
    with pytest.raises(OSError, match=f'{ready} did not appear within 0.5 s'):
        resume([], timeout=0.5, when=str(ready), when_timeout=0.5)
    ready.touch()
    # No simulator in this domain: past the file, it is the pause service it misses.
    with pytest.raises(OSError, match='no sim/pause service after 0.5 s'):
        resume([], timeout=0.5, when=str(ready), when_timeout=0.5)


def test_a_stop_right_after_rclpy_init_ends_it_as_an_interrupt(tmp_path, monkeypatch):
    """A SIGTERM between rclpy.init() and the node: rclpy's handler shuts the context down
    (done here directly, as pytest has a SIGTERM handler of its own). The tool ends as
    stopped, not with a traceback in the session's output."""
    def stopped_meanwhile(*args, **kwargs):
        rclpy.shutdown()
        return real(*args, **kwargs)
    real = rclpy.create_node
    monkeypatch.setattr(rclpy, 'create_node', stopped_meanwhile)
    with pytest.raises(KeyboardInterrupt):
        resume([], timeout=0.5, when=str(tmp_path / 'ready'), when_timeout=0.5)
