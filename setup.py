"""ament_python build of the pm_muscle ROS 2 package."""

from glob import glob

from setuptools import Extension, find_packages, setup

PACKAGE = 'pm_muscle'

# The plant core's integration steps in C (pm_muscle_sim/model/_plant_steps.c).  No fused
# multiply-add: the compiled steps must give the Python reference's doubles bit for bit.
PLANT_STEPS = Extension('pm_muscle_sim.model._plant_steps', ['pm_muscle_sim/model/_plant_steps.c'],
                        extra_compile_args=['-O2', '-ffp-contract=off', '-fno-fast-math'])
# The fits' recursive filter in C (pm_muscle_ident/core/_linear_filter.c): scipy.signal.lfilter's
# doubles without its import; no fused multiply-add either.
LINEAR_FILTER = Extension('pm_muscle_ident.core._linear_filter',
                          ['pm_muscle_ident/core/_linear_filter.c'],
                          extra_compile_args=['-O2', '-ffp-contract=off', '-fno-fast-math'])

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=['pm_muscle_sim', 'pm_muscle_control', 'pm_muscle_ident',
                                    'pm_muscle_sim.*', 'pm_muscle_control.*',
                                    'pm_muscle_ident.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        (f'share/{PACKAGE}/config', glob('config/*.yaml')),
        (f'share/{PACKAGE}/launch', glob('launch/*.launch.py')),
    ],
    package_data={'pm_muscle_ident.files': ['cases/*.yaml'],
                  'pm_muscle_ident.session': ['*.xml']},
    ext_modules=[PLANT_STEPS, LINEAR_FILTER],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='pm_muscle developers',
    maintainer_email='pm_muscle@example.com',
    description='Pneumatic muscle simulator, identification and robust control',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'simulator = pm_muscle_sim.ros.simulator_node:main',
            'controller = pm_muscle_control.ros.controller_node:main',
            'ident_recorder = pm_muscle_ident.ros.recorder_node:main',
            'pm-muscle = pm_muscle_ident.tool.cli:main',
        ],
    },
)
