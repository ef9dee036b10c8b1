"""The learning tests exist only for a plcbc built with libtorch, as their C++ counterparts are
compiled only then."""
import plcbc

collect_ignore = [] if plcbc.Clone is not None else ["test_learning.py"]
