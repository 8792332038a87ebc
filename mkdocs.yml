site_name: sb3-contcontrol
site_description: The continuous-action methods of van Hasselt (2005) as Stable-Baselines3 algorithms
repo_url: https://github.com/sb3-contcontrol/sb3-contcontrol
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Getting started: index.md
  - Thesis mode, replay mode and the presets: common.md
  - Methods:
      - Critic Actor Improvement: cai.md
      - ADHDP: adhdp.md
      - Wire Fitting: wire_fitting.md
      - Interpolating Actors: interpolating_actors.md
  - Environments: environments.md
  - rl-zoo3 and Optuna: zoo.md
  - Benchmarks: benchmarks.md
  - Reproducibility: reproducibility.md
  - Performance: performance.md
  - What is reconstructed: reconstructions.md
  - API reference: api.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            docstring_options:
              warn_unknown_params: false
