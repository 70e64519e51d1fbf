"""session_tool resume --when: started beside the nodes, it waits for the file that says
they are up, then for the simulator, and names whichever it did not get."""
import pytest

from teleop_sessions.session_tool import resume


def test_resume_waits_for_its_file_and_then_for_the_simulator(tmp_path):
    ready = tmp_path / 'ready'
    with pytest.raises(OSError, match=f'{ready} did not appear within 0.5 s'):
        resume([], timeout=0.5, when=str(ready), when_timeout=0.5)
    ready.touch()
    # No simulator in this domain: past the file, it is the pause service it misses.
    with pytest.raises(OSError, match='no sim/pause service after 0.5 s'):
        resume([], timeout=0.5, when=str(ready), when_timeout=0.5)
