"""Mixed-Initiative control, operator tools, recording and evaluation."""
