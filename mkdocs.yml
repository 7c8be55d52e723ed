site_name: spm_vib
site_description: Vibration analysis of spatial parallel robots by screw theory, on Pinocchio
repo_name: spm_vib
docs_dir: docs
strict: true
exclude_docs: |
  _generated/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.highlight

nav:
  - Home: index.md
  - Getting started: getting_started.md
  - User guide:
      - Describing a robot: robot_format.md
      - Importing a Gepetto robot: import_gepetto.md
      - Importing an MJCF robot: import_mjcf.md
      - The three models: models.md
      - Designer outputs: designer.md
      - Sweeps and clusters: sweeps.md
      - The command line: cli.md
      - Options and flags: options.md
  - The method: method.md
  - Conventions: conventions.md
  - The Tricept of the paper: tricept.md
  - The checks: checks.md
  - Benchmarks: benchmarks.md
  - Notebooks:
      - notebooks/index.md
      - The four applications: notebooks/01_four_applications.ipynb
      - The Tricept experiment: notebooks/02_tricept_experiment.ipynb
      - The VRI over the workspace: notebooks/03_vri_workspace.ipynb
      - Your own robot: notebooks/04_your_own_robot.ipynb
      - Designing the Tricept: notebooks/05_tricept_designer.ipynb
  - Package layout: layout.md
  - Contributing: contributing.md
  - Mutation testing: mutation.md
  - API reference:
      - api/index.md
      - spm_vib.base: api/base.md
      - spm_vib.numerics: api/numerics.md
      - spm_vib.description: api/description.md
      - spm_vib.mechanism: api/mechanism.md
      - spm_vib.vibration: api/vibration.md
      - spm_vib.checks: api/checks.md
      - spm_vib.sweeps: api/sweeps.md
      - spm_vib.importers: api/importers.md
      - spm_vib.display: api/display.md
      - spm_vib.cli: api/cli.md

hooks:
  - tools/docs/hooks.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true

plugins:
  - search
  - mkdocs-jupyter:
      include: ["notebooks/*.ipynb"]
      execute: false
      include_source: false
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_options:
              warn_missing_types: false
            show_submodules: true
            show_source: false
            show_root_heading: false
            members_order: source
            filters: ["!^_[^_]"]
            show_if_no_docstring: true
            heading_level: 2
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            extensions:
              - tools/docs/sphinx_roles.py:SphinxRoles
