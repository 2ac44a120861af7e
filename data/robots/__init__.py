"""The robot catalogue's files, shipped as the package ``robmod.robot_files``.

pyproject.toml maps this folder (data/robots, the one copy) to ``robmod.robot_files``, so an installed
robmod — editable, a wheel, or repo2docker's ``pip install .`` — carries every ``*.toml`` here, and
``robmod.robots`` finds them with ``importlib.resources``. Add a robot by adding ``NAME.toml`` here.
"""
