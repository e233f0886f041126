# Set-up is a dependency of every target: a fresh machine needs only `make <target>`.
VENV := .venv
PYTHON := $(VENV)/bin/python
export MUJOCO_GL ?= osmesa

.PHONY: train render test benchmark grasp-report scripted-gait fig6 fig7 fig8 fig9

# OSMesa renders the videos; a C compiler and Python's headers build dmgait/_control_step.c.
$(VENV)/.installed: setup.cfg setup.py constraints.txt dmgait/_control_step.c
	dpkg -s libosmesa6 >/dev/null 2>&1 && command -v cc >/dev/null && \
	  python3 -c 'import os, sysconfig; assert os.path.exists(sysconfig.get_path("include") + "/Python.h")' || \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6 gcc python3-dev)
	test -x $(PYTHON) || python3 -m venv $(VENV)
	$(PYTHON) -m pip install -q --upgrade pip
	$(PYTHON) -m pip install -q -c constraints.txt -e '.[agents,dev]'
	touch $@

# PPO on the default task (gait_sphere_z, 5 M steps); run again to resume it.
train: $(VENV)/.installed
	$(PYTHON) agents/run_ppo.py --run_dir runs/mine/gait_sphere_z \
	  $$(test -f runs/mine/gait_sphere_z/config.json && echo --resume)

render: $(VENV)/.installed
	mkdir -p runs/videos
	$(PYTHON) -m dmgait.render gait_cube_z --out runs/videos/gait_cube_z.mp4

test: $(VENV)/.installed
	$(PYTHON) -m pytest -q tests

benchmark: $(VENV)/.installed
	$(PYTHON) -m dmgait.benchmark

grasp-report: $(VENV)/.installed
	$(PYTHON) -m dmgait.grasp_report

scripted-gait: $(VENV)/.installed
	$(PYTHON) -m dmgait.scripted_gait --task gait_sphere_z

# The paper's Figs. 6-9 from the committed runs: runs/figures/figN.png and figN.json
# (fig7 and fig8 evaluate the z-axis policies, fig6 and fig9 read the runs' metrics).
fig6 fig7 fig8 fig9: $(VENV)/.installed
	$(PYTHON) agents/figures.py $@
