# conda users: `conda env create -f environment.yml && conda activate membrane-flutter`
name: membrane-flutter
channels: [conda-forge, bioconda]
dependencies:
  - python>=3.10
  - numpy>=1.26
  - scipy>=1.11
  - numba>=0.59
  - xarray>=2024.1
  - zarr>=2.17
  - dask>=2024.1
  - pandas>=2.1
  - matplotlib>=3.8
  - snakemake>=8.0
  - snakemake-executor-plugin-slurm>=0.4
  - tqdm>=4.66
  - threadpoolctl>=3
  - pyyaml>=6
  - imageio-ffmpeg>=0.5
  - pillow>=10
  - bokeh>=3.4
  - pytest>=7
  - pytest-xdist>=3
  - pip
  - pip:
      - -e .
