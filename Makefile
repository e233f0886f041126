# Set-up is a dependency of every target: a fresh machine needs only `make <target>`.
VENV := .venv
PYTHON := $(VENV)/bin/python
export MUJOCO_GL ?= osmesa

.PHONY: train render test benchmark grasp-report scripted-gait fig6 fig7 fig8 fig9 reorientation seeds

# OSMesa renders the videos.
$(VENV)/.installed: setup.cfg pyproject.toml constraints.txt
	dpkg -s libosmesa6 >/dev/null 2>&1 || \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6)
	test -x $(PYTHON) || python3 -m venv $(VENV)
	$(PYTHON) -m pip install -q --upgrade pip
	$(PYTHON) -m pip install -q -c constraints.txt -e '.[agents,gym,dev]'
	touch $@

# PPO on the default task (gait_sphere_z, 5 M steps); run again to resume it.
train: $(VENV)/.installed
	$(PYTHON) agents/run_ppo.py --run_dir runs/mine/gait_sphere_z \
	  $$(test -f runs/mine/gait_sphere_z/config.json && echo --resume)

render: $(VENV)/.installed
	mkdir -p runs/videos
	$(PYTHON) -m dmgait.render gait_cube_z --out runs/videos/gait_cube_z.mp4

# Three test processes on the two cores: one waits on a subprocess or Ray's start-up
# while the others compute; idle processes steal tests from busy ones at the end.
test: $(VENV)/.installed
	$(PYTHON) -m pytest -q -n 3 --dist worksteal tests

benchmark: $(VENV)/.installed
	$(PYTHON) -m dmgait.benchmark

grasp-report: $(VENV)/.installed
	$(PYTHON) -m dmgait.grasp_report

scripted-gait: $(VENV)/.installed
	$(PYTHON) -m dmgait.scripted_gait --task gait_sphere_z

# The paper's Figs. 6-9 and the re-orientation table from the committed runs, into
# runs/figures/ (fig7 and fig8 evaluate the z-axis policies; the others read files).
fig6 fig7 fig8 fig9 reorientation seeds: $(VENV)/.installed
	$(PYTHON) agents/figures.py $@
