site_name: xyzw
site_description: Batched, convention-safe 3D math for graphics, games and robotics
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
  palette:
    primary: indigo
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Guide:
      - Euler angles: euler.md
      - Frames and coordinate spaces: frames.md
      - Camera and screen: camera.md
      - Conventions: conventions.md
      - Interop with engines, NumPy and scipy: interop.md
      - Coming from scipy: from-scipy.md
      - Lie groups: lie.md
      - Seeing transforms (plots): plot.md
      - The explorer: explore.md
      - The command: cli.md
      - A primer, derived by the library: primer.md
      - Precision: precision.md
      - Performance: performance.md
      - Backends (PyTorch, JAX, Dask): backends.md
  - API reference:
      - Points, vectors and normals: reference/values.md
      - Rotations, quaternions and Euler angles: reference/rotations.md
      - Transforms: reference/transforms.md
      - Camera and projection: reference/camera.md
      - Frames and conventions: reference/frames.md
      - Interpolation and Lie groups: reference/lie.md
      - Arrays (linalg, vec, basis): reference/arrays.md
      - Errors: reference/errors.md
      - Rendering, plots and the explorer: reference/apps.md
  - Developers:
      - Architecture: dev/ARCHITECTURE.md
