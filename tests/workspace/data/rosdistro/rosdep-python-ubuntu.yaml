# ros/rosdistro 8468e88ccd523427f9131e39d2af0938f1c298b2 (2026-08-22T10:22:07-07:00) rosdep/python.yaml: every key, its ubuntu rule only
"adafruit-ads1x15-pip": {"pip": {"packages": ["Adafruit-ADS1x15"]}}
"adafruit-gpio-pip": {"pip": {"packages": ["Adafruit-GPIO"]}}
"adafruit-mcp3008-pip": {"pip": {"packages": ["Adafruit-MCP3008"]}}
"adafruit-pca9685-pip": {"pip": {"packages": ["adafruit-pca9685"]}}
"astrometry-pip": {"pip": {"packages": ["astrometry"]}}
"autograd-pip": {"pip": {"packages": ["autograd"]}}
"autolab-core-pip": {"pip": {"packages": ["autolab-core"]}}
"autolab-perception-pip": {"pip": {"packages": ["autolab_perception"]}}
"autolab-visualization-pip": {"pip": {"packages": ["visualization"]}}
"awsiotpythonsdk-pip": {"pip": {"packages": ["awsiotpythonsdk"]}}
"azure-core-pip": {"pip": {"packages": ["azure-core"]}}
"azure-iothub-device-client-pip": {"pip": {"packages": ["azure-iothub-device-client"]}}
"azure-mgmt-storage-pip": {"pip": {"packages": ["azure-mgmt-storage"]}}
"azure-storage-file-share-pip": {"pip": {"packages": ["azure-storage-file-share"]}}
"black": {"*": ["black"], "bionic": null}
"canopen-pip": {"pip": {"packages": ["canopen"]}}
"carla-pip": {"pip": {"packages": ["carla"]}}
"casadi-pip": {"pip": {"packages": ["casadi"]}}
"cmakelint-pip": {"pip": {"packages": ["cmakelint"]}}
"cppcheck-junit-pip": {"pip": {"packages": ["cppcheck-junit"]}}
"cython": ["cython"]
"cython3": ["cython3"]
"datamodel-code-generator": {"*": {"pip": {"packages": ["datamodel-code-generator"]}}, "resolute": ["python3-datamodel-code-generator"]}
"dpath-pip": {"pip": {"packages": ["dpath"]}}
"ds4drv-pip": {"pip": {"packages": ["ds4drv"]}}
"epydoc": ["python-epydoc"]
"exhale-pip": {"pip": {"packages": ["exhale"]}}
"gunicorn": ["gunicorn"]
"gym-pip": {"pip": {"packages": ["gym"]}}
"imgaug-pip": {"pip": {"packages": ["imgaug"]}}
"intelhex-pip": {"pip": {"packages": ["intelhex"]}}
"ipython": ["ipython"]
"ipython3": ["ipython3"]
"jupyter-nbconvert": {"*": ["jupyter-nbconvert"]}
"jupyter-notebook": {"*": ["jupyter-notebook"]}
"libgv-python": ["libgv-python"]
"libshiboken2-dev": ["libshiboken2-dev"]
"mcap-ros2-support": {"pip": {"packages": ["mcap-ros2-support"]}}
"mercurial": null
"meson": ["meson"]
"nuitka": ["nuitka"]
"onvif_zeep": {"pip": {"packages": ["onvif_zeep"]}}
"opcua-pip": {"pip": {"packages": ["opcua"]}}
"paramiko": ["python-paramiko"]
"photutils-pip": {"pip": {"packages": ["photutils"]}}
"pi-ina219-pip": {"pip": {"packages": ["pi-ina219"]}}
"pika": ["python-pika"]
"platformio": {"*": ["platformio"], "focal": null}
"pydocstyle": ["pydocstyle"]
"pydrive-pip": {"pip": {"packages": ["PyDrive"]}}
"pyflakes3": ["pyflakes3"]
"pymap3d-pip": {"*": null, "bionic": {"pip": {"packages": ["pymap3d"]}}, "focal": {"pip": {"packages": ["pymap3d"]}}}
"pymodbustcp-pip": {"pip": {"packages": ["pyModbusTCP"]}}
"pynput-pip": {"pip": {"packages": ["pynput"]}}
"pyosmium": ["python-pyosmium"]
"pyper-pip": {"pip": {"packages": ["pyper"]}}
"pyqt4-dev-tools": ["pyqt4-dev-tools"]
"pyqt5-dev-tools": ["pyqt5-dev-tools"]
"pyqt6-dev-tools": {"*": ["pyqt6-dev-tools"], "focal": null, "jammy": null}
"pyrebase-pip": {"pip": {"packages": ["pyrebase"]}}
"pyro4": ["python2-pyro4"]
"pyros-setup-pip": {"pip": {"packages": ["pyros-setup"]}}
"pyside-tools": ["pyside-tools"]
"python": {"bionic": ["python-dev"]}
"python-absl-py-pip": {"pip": {"packages": ["absl-py"]}}
"python-adafruit-bno055-pip": {"pip": {"packages": ["adafruit_bno055"]}}
"python-amqp": ["python-amqp"]
"python-aniso8601": {"bionic": ["python-aniso8601"]}
"python-annoy-pip": {"pip": {"packages": ["annoy"]}}
"python-anyjson": ["python-anyjson"]
"python-argh": ["python-argh"]
"python-argparse": {"*": []}
"python-astor-pip": {"pip": {"packages": ["astor"]}}
"python-attrs-pip": null
"python-avahi": ["python-avahi"]
"python-backports.ssl-match-hostname": {"bionic": ["python-backports.ssl-match-hostname"]}
"python-beautifulsoup": ["python-beautifulsoup"]
"python-bitstring-pip": {"pip": {"packages": ["bitstring"]}}
"python-blinker": ["python-blinker"]
"python-boltons": {"*": ["python-boltons"]}
"python-box2d": ["python-box2d"]
"python-cbor": ["python-cbor"]
"python-celery": ["python-celery"]
"python-chainer-mask-rcnn-pip": {"pip": {"depends": ["cython", "python-numpy"], "packages": ["chainer-mask-rcnn"]}}
"python-chainer-pip": {"pip": {"packages": ["chainer"]}}
"python-chainercv-pip": {"pip": {"depends": ["cython", "python-numpy"], "packages": ["chainercv"]}}
"python-cheetah": ["python-cheetah"]
"python-cherrypy": ["python-cherrypy3"]
"python-clearsilver": ["python-clearsilver"]
"python-cobs-pip": {"pip": {"packages": ["cobs"]}}
"python-concurrent.futures": ["python-concurrent.futures"]
"python-configparser": ["python-configparser"]
"python-construct-pip": {"pip": {"packages": ["construct"]}}
"python-control-pip": {"pip": {"packages": ["control"]}}
"python-cookiecutter-pip": {"pip": {"packages": ["cookiecutter"]}}
"python-cpplint": {"pip": {"packages": ["cpplint"]}}
"python-crccheck-pip": {"pip": {"packages": ["crccheck"]}}
"python-crypto": {"bionic": ["python-crypto"]}
"python-cvxpy-pip": {"pip": {"packages": ["cvxpy"]}}
"python-cython-pip": {"pip": {"packages": ["cython"]}}
"python-deap-pip": {"pip": ["deap"]}
"python-debian": {"bionic": ["python-debian"]}
"python-deepdiff-pip": {"pip": ["deepdiff"]}
"python-defer-pip": {"pip": {"packages": ["defer"]}}
"python-dialogflow-pip": {"pip": {"packages": ["dialogflow"]}}
"python-docx": {"pip": ["python-docx"]}
"python-dt-apriltags-pip": {"pip": ["dt-apriltags"]}
"python-duckdb-pip": null
"python-dxfgrabber-pip": {"pip": ["dxfgrabber"]}
"python-easygui": ["python-easygui"]
"python-enum": ["python-enum"]
"python-enum34": ["python-enum34"]
"python-enum34-pip": {"pip": {"packages": ["enum34"]}}
"python-face-alignment-pip": {"pip": {"packages": ["face-alignment"]}}
"python-face-recognition-pip": {"pip": {"packages": ["face_recognition"]}}
"python-fastdtw-pip": {"pip": {"packages": ["python-fastdtw"]}}
"python-fcl-pip": {"pip": {"depends": ["libfcl-dev"], "packages": ["python-fcl"]}}
"python-fcn-pip": {"pip": {"depends": ["liblapack-dev"], "packages": ["fcn"]}}
"python-fixtures": ["python-fixtures"]
"python-flask-appbuilder-pip": {"pip": {"packages": ["flask-appbuilder"]}}
"python-flask-cors-pip": {"pip": {"packages": ["flask-cors"]}}
"python-flask-restful": null
"python-flatdict-pip": {"pip": {"packages": ["flatdict"]}}
"python-freezegun-pip": {"pip": {"packages": ["freezegun"]}}
"python-frozendict": ["python-frozendict"]
"python-fuzzywuzzy-pip": {"pip": {"packages": ["fuzzywuzzy"]}}
"python-fysom": {"pip": {"packages": ["fysom"]}}
"python-gTTS-pip": {"pip": {"packages": ["gTTS"]}}
"python-gcloud-pip": {"pip": {"packages": ["gcloud"]}}
"python-gdown-pip": {"pip": {"packages": ["gdown"]}}
"python-genshi": ["python-genshi"]
"python-geocoder-pip": {"pip": {"packages": ["geocoder"]}}
"python-gevent": ["python-gevent"]
"python-github-pip": {"pip": {"packages": ["PyGithub"]}}
"python-gitpython-pip": {"pip": {"packages": ["gitpython"]}}
"python-glpk-pip": {"pip": {"packages": ["glpk"]}}
"python-gobject": {"*": null, "bionic": ["python-gobject"], "focal": ["python-gobject"]}
"python-google-cloud-bigquery-pip": {"pip": {"packages": ["google-cloud-bigquery"]}}
"python-google-cloud-speech-pip": {"pip": {"packages": ["google-cloud-speech"]}}
"python-google-cloud-storage-pip": {"pip": {"packages": ["google-cloud-storage"]}}
"python-google-cloud-texttospeech-pip": {"pip": {"packages": ["google-cloud-texttospeech"]}}
"python-google-cloud-vision-pip": {"pip": {"packages": ["google-cloud-vision"]}}
"python-gputil-pip": {"pip": {"packages": ["gputil"]}}
"python-graphitesend-pip": {"pip": {"packages": ["graphitesend"]}}
"python-graphviz-pip": {"pip": {"packages": ["graphviz"]}}
"python-gridfs": null
"python-gst": null
"python-gst-1.0": ["python-gst-1.0"]
"python-gurobipy-pip": {"pip": {"packages": ["gurobipy"]}}
"python-imaging": {"*": ["python-pil"]}
"python-imaging-imagetk": ["python-pil.imagetk"]
"python-impacket": ["python-impacket"]
"python-inject-pip": {"pip": {"packages": ["inject"]}}
"python-inotify-simple-pip": {"pip": {"packages": ["inotify-simple"]}}
"python-inputs-pip": {"pip": {"packages": ["inputs"]}}
"python-ipdb": ["python-ipdb"]
"python-is-python3": {"*": ["python-is-python3"], "bionic": null}
"python-itsdangerous": {"*": null, "bionic": ["python-itsdangerous"]}
"python-j1939-pip": {"pip": {"packages": ["j1939"]}}
"python-jasmine-pip": {"pip": {"packages": ["jasmine"]}}
"python-jetson-gpio-pip": {"pip": {"packages": ["Jetson.GPIO"]}}
"python-jetson-stats-pip": {"pip": {"packages": ["jetson-stats"]}}
"python-jira-pip": {"pip": {"packages": ["jira"]}}
"python-jsonpyes-pip": {"pip": {"packages": ["jsonpyes"]}}
"python-jsonref-pip": {"pip": {"packages": ["jsonref"]}}
"python-jsonschema-pip": {"pip": {"packages": ["jsonschema"]}}
"python-kdtree": {"pip": {"packages": ["kdtree"]}}
"python-keras-pip": {"pip": {"packages": ["keras"]}}
"python-keras-rl-pip": {"pip": {"packages": ["keras-rl"]}}
"python-kml": ["python-kml"]
"python-kombu": ["python-kombu"]
"python-kombu-pip": {"pip": {"packages": ["kombu"]}}
"python-levenshtein": ["python-levenshtein"]
"python-libpgm-pip": {"pip": {"packages": ["libpgm"]}}
"python-librabbitmq-pip": {"pip": {"depends": ["librabbitmq-dev"], "packages": ["librabbitmq"]}}
"python-lindypy-pip": {"pip": {"packages": ["lindypy"]}}
"python-lttngust": {"pip": {"packages": ["python-lttngust"]}}
"python-luis-pip": {"pip": {"packages": ["luis"]}}
"python-lzf-pip": {"pip": {"packages": ["python-lzf"]}}
"python-mahotas": {"pip": {"packages": ["mahotas"]}}
"python-math3d-pip": {"pip": {"packages": ["math3d"]}}
"python-monotonic": ["python-monotonic"]
"python-msgpack": ["python-msgpack"]
"python-multicast": {"pip": ["py-multicast"]}
"python-multiprocess-pip": {"pip": {"packages": ["multiprocess"]}}
"python-mysqldb": ["python-mysqldb"]
"python-namedlist-pip": {"pip": {"packages": ["namedlist"]}}
"python-nclib-pip": {"pip": {"packages": ["nclib"]}}
"python-netaddr": {"bionic": ["python-netaddr"]}
"python-netcdf4": ["python-netcdf4"]
"python-netifaces": {"bionic": ["python-netifaces"]}
"python-networkmanager": ["python-networkmanager"]
"python-networkx": {"*": ["python-networkx"]}
"python-nose": {"*": ["python-nose"]}
"python-ntplib": ["python-ntplib"]
"python-numpy": {"bionic": ["python-numpy"], "focal": ["python-numpy"]}
"python-numpy-quaternion-pip": {"pip": {"packages": ["numpy-quaternion"]}}
"python-numpy-stl-pip": {"pip": {"packages": ["numpy-stl"]}}
"python-numpydoc": ["python-numpydoc"]
"python-oauth2": null
"python-oauth2client": ["python-oauth2client"]
"python-objectpath-pip": {"pip": {"packages": ["objectpath"]}}
"python-omniorb": {"focal": ["python-omniorb", "python-omniorb-omg", "omniidl-python"]}
"python-open3d-pip": {"pip": {"packages": ["open3d-python"]}}
"python-opencv": ["python-opencv"]
"python-opencv-contrib-pip": {"pip": {"packages": ["opencv-contrib-python"]}}
"python-opengl": {"bionic": ["python-opengl"]}
"python-openssl": ["python-openssl"]
"python-oyaml-pip": {"pip": {"packages": ["oyaml"]}}
"python-packaging": ["python-packaging"]
"python-paho-mqtt": {"bionic": ["python-paho-mqtt"]}
"python-paho-mqtt-pip": {"pip": {"packages": ["paho-mqtt"]}}
"python-pandacan-pip": {"pip": {"packages": ["pandacan"]}}
"python-pandas": ["python-pandas"]
"python-parameterized": {"bionic": ["python-parameterized"]}
"python-paramiko": ["python-paramiko"]
"python-parse": ["python-parse"]
"python-parso": {"bionic": ["python-parso"]}
"python-passlib": ["python-passlib"]
"python-pastedeploy": ["python-pastedeploy"]
"python-path.py": {"pip": {"packages": ["path.py"]}}
"python-pathlib": ["python-pathlib"]
"python-pathlib2": {"*": ["python-pathlib2"]}
"python-pathos-pip": {"pip": {"packages": ["pathos"]}}
"python-pathtools": null
"python-pathvalidate-pip": null
"python-pbr": ["python-pbr"]
"python-pcapy": ["python-pcapy"]
"python-pcg-gazebo-pip": {"pip": {"depends": ["libspatialindex-dev", "geos", "pybind11-dev"], "packages": ["pcg-gazebo"]}}
"python-pep8": {"*": ["python-pep8"]}
"python-percol": {"pip": {"packages": ["percol"]}}
"python-periphery-pip": {"pip": {"packages": ["python-periphery"]}}
"python-persist-queue-pip": {"pip": {"packages": ["persist-queue"]}}
"python-pexpect": ["python-pexpect"]
"python-photutils-pip": {"pip": {"packages": ["photutils"]}}
"python-pip": ["python-pip"]
"python-piper-tts-pip": null
"python-pixel-ring-pip": {"pip": {"packages": ["pixel-ring"]}}
"python-pkg-resources": ["python-pkg-resources"]
"python-planar-pip": {"pip": {"packages": ["planar"]}}
"python-ply-pip": null
"python-pymodbus-pip": {"pip": {"packages": ["pymodbus"]}}
"python-pytorch-pip": {"pip": {"packages": ["torch", "torchvision"]}}
"python-qt5-bindings-quick": ["python-pyqt5.qtquick"]
"python-qwt5-qt4": ["python-qwt5-qt4"]
"python-readchar-pip": {"pip": {"packages": ["readchar"]}}
"python-redis-pip": {"pip": {"packages": ["redis"]}}
"python-responses-pip": {"pip": {"packages": ["responses"]}}
"python-rosdistro": null
"python-rosinstall": {"*": ["python-rosinstall"]}
"python-rpi.gpio": {"bionic": ["python-rpi.gpio"]}
"python-rpi.gpio-pip": {"pip": {"packages": ["RPi.GPIO"]}}
"python-rrdtool": null
"python-rx-pip": {"pip": {"packages": ["rx"]}}
"python-sbp-pip": {"pip": {"packages": ["sbp"]}}
"python-scipy": {"*": ["python-scipy"]}
"python-selectors2-pip": {"pip": {"packages": ["selectors2"]}}
"python-selenium-pip": {"pip": {"packages": ["selenium"]}}
"python-singledispatch": ["python-singledispatch"]
"python-sip4": null
"python-six": ["python-six"]
"python-skimage-pip": {"pip": {"packages": ["scikit-image"]}}
"python-slackclient-pip": {"pip": {"packages": ["slackclient"]}}
"python-slacker-cli": {"pip": {"packages": ["slacker-cli"]}}
"python-slycot-pip": {"pip": {"packages": ["slycot"]}}
"python-sortedcontainers-pip": {"pip": {"packages": ["sortedcontainers"]}}
"python-sparqlwrapper": ["python-sparqlwrapper"]
"python-speechrecognition-pip": {"pip": {"packages": ["speechrecognition"]}}
"python-spidev-pip": {"*": {"pip": {"packages": ["spidev"]}}, "jammy": ["python3-spidev"], "noble": ["python3-spidev"]}
"python-sqlite": ["python-sqlite"]
"python-statistics-pip": {"pip": {"packages": ["statistics"]}}
"python-statsd": ["python-statsd"]
"python-subprocess32": {"*": ["python-subprocess32"]}
"python-support": ["python-support"]
"python-svn": ["python-svn"]
"python-tablib": ["python-tablib"]
"python-tablib-pip": {"pip": {"packages": ["tablib"]}}
"python-tabulate-pip": {"pip": {"packages": ["tabulate"]}}
"python-tblib": ["python-tblib"]
"python-telegram-bot": {"pip": {"packages": ["python-telegram-bot"]}}
"python-tensorflow-gpu-pip": {"pip": {"packages": ["tensorflow-gpu"]}}
"python-tensorflow-hub-pip": {"pip": {"packages": ["tensorflow-hub"]}}
"python-tensorflow-pip": {"pip": {"packages": ["tensorflow"]}}
"python-tensorflow-serving-api-pip": {"pip": {"packages": ["tensorflow-serving-api"]}}
"python-testscenarios": ["python-testscenarios"]
"python-testtools": ["python-testtools"]
"python-tftpy": ["python-tftpy"]
"python-theano": null
"python-tornado-couchdb-pip": {"pip": {"packages": ["tornado-couchdb"]}}
"python-tornado-pip": {"pip": {"packages": ["tornado"]}}
"python-transforms3d-pip": {"pip": {"packages": ["transforms3d"]}}
"python-trep": {"pip": {"packages": ["trep"]}}
"python-twilio-pip": {"pip": {"packages": ["twilio"]}}
"python-twisted-bin": ["python-twisted-bin"]
"python-twisted-core": ["python-twisted-core"]
"python-twisted-web": ["python-twisted-web"]
"python-twitter": ["python-twitter"]
"python-typing": {"*": ["python-typing"]}
"python-typing-pip": {"pip": {"packages": ["typing"]}}
"python-tzlocal-pip": {"pip": {"packages": ["tzlocal"]}}
"python-unittest2": ["python-unittest2"]
"python-urlgrabber": ["python-urlgrabber"]
"python-utm-pip": {"pip": {"packages": ["utm"]}}
"python-validictory-pip": {"pip": {"packages": ["validictory"]}}
"python-vcstools": null
"python-vine-pip": {"pip": {"packages": ["vine"]}}
"python-virtualenv": ["python-virtualenv"]
"python-visual": ["python-visual"]
"python-vlc-pip": {"pip": {"packages": ["python-vlc"]}}
"python-vtk": {"bionic": ["python-vtk6"]}
"python-w1thermsensor-pip": {"pip": {"packages": ["w1thermsensor"]}}
"python-walrus-pip": {"pip": {"packages": ["walrus"]}}
"python-webob": ["python-webob"]
"python-webrtcvad-pip": {"pip": {"packages": ["webrtcvad"]}}
"python-webtest": ["python-webtest"]
"python-ws4py": ["python-ws4py"]
"python-ws4py-pip": {"pip": {"packages": ["ws4py"]}}
"python-wstool": ["python-wstool"]
"python-wtforms": ["python-wtforms"]
"python-wxtools": ["python-wxtools"]
"python-xlrd": ["python-xlrd"]
"python-xmlplain-pip": {"pip": {"packages": ["xmlplain"]}}
"python-yamale-pip": {"pip": {"packages": ["yamale"]}}
"python-yaml": {"bionic": ["python-yaml"], "focal": ["python-yaml"]}
"python3": ["python3-dev"]
"python3-aabbtree-pip": null
"python3-absl": {"*": ["python3-absl"], "focal": {"pip": {"packages": ["absl-py"]}}}
"python3-adafruit-blinka-pip": {"pip": {"packages": ["Adafruit-Blinka"]}}
"python3-adafruit-circuitpython-ads1x15-pip": {"pip": {"packages": ["adafruit-circuitpython-ads1x15"]}}
"python3-adafruit-circuitpython-bno055-pip": {"pip": {"packages": ["adafruit-circuitpython-bno055"]}}
"python3-adafruit-circuitpython-bno08x-pip": {"pip": {"packages": ["adafruit-circuitpython-bno08x"]}}
"python3-adafruit-circuitpython-lsm9ds0-pip": {"pip": {"packages": ["adafruit-circuitpython-lsm9ds0"]}}
"python3-adafruit-circuitpython-mcp230xx-pip": {"pip": {"packages": ["adafruit-circuitpython-mcp230xx"]}}
"python3-adafruit-circuitpython-motor-pip": null
"python3-adafruit-circuitpython-mpu6050-pip": {"pip": {"packages": ["adafruit-circuitpython-mpu6050"]}}
"python3-adafruit-servokit-pip": null
"python3-adapt-parser-pip": {"pip": {"packages": ["adapt-parser"]}}
"python3-ahrs-pip": {"pip": {"packages": ["ahrs"]}}
"python3-aio-pika-pip": {"*": {"pip": {"packages": ["aio-pika"]}}, "noble": ["python3-aio-pika"]}
"python3-aiofiles": ["python3-aiofiles"]
"python3-aiohttp": ["python3-aiohttp"]
"python3-aiohttp-cors": ["python3-aiohttp-cors"]
"python3-aiortc": {"*": ["python3-aiortc"], "focal": {"pip": {"packages": ["aortc"]}}}
"python3-albumentations-pip": {"pip": {"packages": ["albumentations"]}}
"python3-alembic": ["python3-alembic"]
"python3-alive-progress-pip": null
"python3-alsaaudio": ["python3-alsaaudio"]
"python3-ansible-runner-pip": {"*": {"pip": {"packages": ["ansible-runner"]}}, "jammy": ["python3-ansible-runner"], "noble": ["python3-ansible-runner"]}
"python3-antlr4": {"*": ["python3-antlr4"], "focal": null}
"python3-anytree-pip": {"pip": {"packages": ["anytree"]}}
"python3-apa102-pi-pip": {"pip": {"packages": ["apa102-pi"]}}
"python3-apscheduler": ["python3-apscheduler"]
"python3-apt": ["python3-apt"]
"python3-argcomplete": ["python3-argcomplete"]
"python3-asn1tools-pip": null
"python3-astrometry-pip": {"pip": {"packages": ["astrometry"]}}
"python3-astropy": ["python3-astropy"]
"python3-astropy-pip": {"pip": {"packages": ["astropy"]}}
"python3-asyncssh": ["python3-asyncssh"]
"python3-attrs": ["python3-attr"]
"python3-autobahn": ["python3-autobahn"]
"python3-awsiotclient-pip": null
"python3-awsiotsdk-pip": {"pip": {"packages": ["awsiotsdk"]}}
"python3-azure-storage": ["python3-azure-storage"]
"python3-babel": ["python3-babel"]
"python3-babeltrace": ["python3-babeltrace"]
"python3-backoff-pip": {"*": {"pip": {"packages": ["backoff"]}}, "jammy": ["python3-backoff"], "noble": ["python3-backoff"]}
"python3-bcrypt": ["python3-bcrypt"]
"python3-beartype": {"*": ["python3-beartype"], "focal": null, "jammy": null}
"python3-bidict": {"*": ["python3-bidict"], "bionic": null}
"python3-bitarray": ["python3-bitarray"]
"python3-bitstring": ["python3-bitstring"]
"python3-bleak": {"*": ["python3-bleak"], "focal": null, "jammy": null}
"python3-bloom": ["python3-bloom"]
"python3-bluerobotics-ping-pip": {"pip": {"packages": ["bluerobotics-ping"]}}
"python3-bluez": {"*": ["python3-bluez"], "bionic": null}
"python3-bokeh-pip": {"pip": {"packages": ["bokeh"]}}
"python3-bosdyn-api-pip": {"pip": {"packages": ["bosdyn-api", "bosdyn-choreography-protos"]}}
"python3-bosdyn-client-pip": {"pip": {"packages": ["bosdyn-client", "bosdyn-choreography-client"]}}
"python3-bosdyn-core-pip": {"pip": {"packages": ["bosdyn-core"]}}
"python3-bosdyn-mission-pip": {"pip": {"packages": ["bosdyn-mission"]}}
"python3-boto3": ["python3-boto3"]
"python3-bottle": ["python3-bottle"]
"python3-box": {"*": ["python3-box"], "bionic": {"pip": {"packages": ["python-box"]}}, "focal": {"pip": {"packages": ["python-box"]}}}
"python3-breathe": ["python3-breathe"]
"python3-bs4": ["python3-bs4"]
"python3-bson": ["python3-bson"]
"python3-build": {"*": ["python3-build"], "focal": null}
"python3-cairo": ["python3-cairo"]
"python3-cairosvg": ["python3-cairosvg"]
"python3-can": {"*": ["python3-can"]}
"python3-can-j1939-pip": {"pip": {"packages": ["can-j1939"]}}
"python3-cantools-pip": {"pip": {"packages": ["cantools"]}}
"python3-catkin-lint": {"*": ["catkin-lint"], "bionic": null}
"python3-catkin-pkg": ["python3-catkin-pkg"]
"python3-catkin-pkg-modules": ["python3-catkin-pkg-modules"]
"python3-catkin-sphinx": {"*": null, "focal": ["python3-catkin-sphinx"]}
"python3-catkin-tools": ["python3-catkin-tools"]
"python3-cbor2": {"*": ["python3-cbor2"], "bionic": {"pip": {"packages": ["cbor2"]}}, "focal": {"pip": {"packages": ["cbor2"]}}}
"python3-certifi": ["python3-certifi"]
"python3-cffi": ["python3-cffi"]
"python3-chainer-pip": {"pip": {"packages": ["chainer"]}}
"python3-charisma-sdk-pip": {"pip": {"packages": ["charisma-sdk"]}}
"python3-cherrypy3": ["python3-cherrypy3"]
"python3-click": ["python3-click"]
"python3-colcon-common-extensions": ["python3-colcon-common-extensions"]
"python3-colcon-meson": {"jammy": ["python3-colcon-meson"]}
"python3-collada": {"*": ["python3-collada"], "bionic": null}
"python3-collada-pip": {"pip": {"packages": ["pycollada"]}}
"python3-colorama": ["python3-colorama"]
"python3-colorcet": {"*": ["python3-colorcet"], "bionic": {"pip": {"packages": ["colorcet"]}}, "focal": {"pip": {"packages": ["colorcet"]}}}
"python3-colorlog": ["python3-colorlog"]
"python3-conan-pip": {"pip": {"packages": ["conan"]}}
"python3-connexion-pip": {"pip": {"packages": ["connexion"]}}
"python3-construct": ["python3-construct"]
"python3-cookiecutter": {"*": ["python3-cookiecutter"], "focal": null}
"python3-copier-pip": null
"python3-coverage": ["python3-coverage"]
"python3-crc16-pip": {"pip": {"packages": ["crc16"]}}
"python3-crcmod": ["python3-crcmod"]
"python3-cryptography": ["python3-cryptography"]
"python3-customtkinter-pip": null
"python3-cvxopt": ["python3-cvxopt"]
"python3-cvxpy-pip": {"pip": {"packages": ["cvxpy"]}}
"python3-cycler": ["python3-cycler"]
"python3-dash-cytoscape-pip": null
"python3-dash-pip": null
"python3-dataclasses-json": {"*": ["python3-dataclasses-json"], "bionic": null, "focal": null}
"python3-datadog-pip": {"pip": {"packages": ["datadog"]}}
"python3-dateutil": ["python3-dateutil"]
"python3-dbus": ["python3-dbus"]
"python3-decorator": ["python3-decorator"]
"python3-deepdiff": {"*": ["python3-deepdiff"], "bionic": {"pip": {"packages": ["deepdiff"]}}}
"python3-defusedxml": ["python3-defusedxml"]
"python3-deprecated": {"*": ["python3-deprecated"], "bionic": null}
"python3-depthai-pip": {"pip": {"packages": ["depthai"]}}
"python3-dev": ["python3-dev"]
"python3-dill": ["python3-dill"]
"python3-distro": ["python3-distro"]
"python3-distutils": {"*": null, "bionic": ["python3-distutils"], "focal": ["python3-distutils"], "jammy": ["python3-distutils"]}
"python3-django": ["python3-django"]
"python3-django-cors-headers": ["python3-django-cors-headers"]
"python3-django-extensions": ["python3-django-extensions"]
"python3-django-extra-views": ["python3-django-extra-views"]
"python3-djangorestframework": ["python3-djangorestframework"]
"python3-dlib-pip": {"pip": {"depends": ["cmake", "build-essential", "python3-dev"], "packages": ["dlib"]}}
"python3-dm-env-pip": null
"python3-do-mpc-pip": {"pip": {"packages": ["do-mpc"]}}
"python3-docker": ["python3-docker"]
"python3-docopt": ["python3-docopt"]
"python3-docstring-parser": {"*": ["python3-docstring-parser"], "focal": {"pip": {"packages": ["docstring-parser"]}}, "jammy": {"pip": {"packages": ["docstring-parser"]}}}
"python3-docutils": ["python3-docutils"]
"python3-dotenv": ["python3-dotenv"]
"python3-dubins-pip": {"pip": {"packages": ["dubins"]}}
"python3-easydict": {"*": ["python3-easydict"], "bionic": {"pip": {"packages": ["easydict"]}}, "focal": {"pip": {"packages": ["easydict"]}}}
"python3-easysnmp": {"*": ["python3-easysnmp"], "focal": {"pip": {"packages": ["easysnmp"]}}, "jammy": {"pip": {"packages": ["easysnmp"]}}}
"python3-einops-pip": {"pip": {"packages": ["einops"]}}
"python3-elasticsearch": ["python3-elasticsearch"]
"python3-emoji": {"*": ["python3-emoji"], "bionic": {"pip": {"packages": ["emoji"]}}, "focal": {"pip": {"packages": ["emoji"]}}}
"python3-empy": ["python3-empy"]
"python3-environs-pip": {"pip": {"packages": ["environs"]}}
"python3-evdev": ["python3-evdev"]
"python3-events-pip": {"pip": {"packages": ["Events"]}}
"python3-expiringdict": ["python3-expiringdict"]
"python3-ezdxf": {"*": ["python3-ezdxf"], "bionic": {"pip": {"packages": ["ezdxf"]}}, "focal": {"pip": {"packages": ["ezdxf"]}}}
"python3-fabric": ["python3-fabric"]
"python3-facenet-pytorch-pip": null
"python3-faiss": {"*": ["python3-faiss"], "focal": {"pip": ["faiss-cpu"]}, "noble": {"pip": ["faiss-cpu"]}}
"python3-falcon": ["python3-falcon"]
"python3-fann2": ["python3-fann2"]
"python3-fanucpy-pip": null
"python3-fastapi": {"*": ["python3-fastapi"], "bionic": {"pip": {"packages": ["fastapi"]}}, "focal": {"pip": {"packages": ["fastapi"]}}}
"python3-fasteners-pip": {"*": {"pip": {"packages": ["fasteners"]}}, "jammy": ["python3-fasteners"], "noble": ["python3-fasteners"]}
"python3-fastjsonschema": {"*": ["python3-fastjsonschema"], "focal": null}
"python3-fastkml": ["python3-fastkml"]
"python3-fastnumbers-pip": {"pip": {"packages": ["fastnumbers"]}}
"python3-fcn-pip": {"pip": {"depends": ["liblapack-dev"], "packages": ["fcn"]}}
"python3-filelock": ["python3-filelock"]
"python3-filetype-pip": {"pip": {"packages": ["filetype"]}}
"python3-filfinder-pip": {"pip": {"packages": ["fil_finder"]}}
"python3-filterpy-pip": null
"python3-fiona": ["python3-fiona"]
"python3-flake8": ["python3-flake8"]
"python3-flake8-black": {"*": {"pip": {"packages": ["flake8-black"]}}, "noble": ["python3-flake8-black"]}
"python3-flake8-blind-except": {"*": ["python3-flake8-blind-except"], "bionic": null, "focal": null}
"python3-flake8-blind-except-pip": {"pip": {"packages": ["flake8-blind-except"]}}
"python3-flake8-builtins": {"*": ["python3-flake8-builtins"], "bionic": null, "focal": null}
"python3-flake8-builtins-pip": {"pip": {"packages": ["flake8-builtins"]}}
"python3-flake8-class-newline": {"*": ["python3-flake8-class-newline"], "bionic": null, "focal": null}
"python3-flake8-class-newline-pip": {"pip": {"packages": ["flake8-class-newline"]}}
"python3-flake8-comprehensions": {"*": ["python3-flake8-comprehensions"], "bionic": null, "focal": null}
"python3-flake8-comprehensions-pip": {"pip": {"packages": ["flake8-comprehensions"]}}
"python3-flake8-deprecated": {"*": ["python3-flake8-deprecated"], "bionic": null, "focal": null}
"python3-flake8-deprecated-pip": {"pip": {"packages": ["flake8-deprecated"]}}
"python3-flake8-docstrings": ["python3-flake8-docstrings"]
"python3-flake8-docstrings-pip": {"pip": {"packages": ["flake8-docstrings"]}}
"python3-flake8-import-order": {"*": ["python3-flake8-import-order"], "bionic": null, "focal": null}
"python3-flake8-import-order-pip": {"pip": {"packages": ["flake8-import-order"]}}
"python3-flake8-isort": {"pip": {"packages": ["flake8-isort"]}}
"python3-flake8-quotes": {"*": ["python3-flake8-quotes"], "bionic": null, "focal": null}
"python3-flake8-quotes-pip": {"pip": {"packages": ["flake8-quotes"]}}
"python3-flaky": ["python3-flaky"]
"python3-flask": ["python3-flask"]
"python3-flask-bcrypt": ["python3-flask-bcrypt"]
"python3-flask-cors": {"*": ["python3-flask-cors"], "bionic": null}
"python3-flask-jwt-extended": {"*": ["python3-python-flask-jwt-extended"], "bionic": {"pip": {"packages": ["flask-jwt-extended"]}}}
"python3-flask-migrate": ["python3-flask-migrate"]
"python3-flask-restplus-pip": {"pip": {"packages": ["flask-restplus"]}}
"python3-flask-socketio": ["python3-flask-socketio"]
"python3-flask-sqlalchemy": ["python3-flask-sqlalchemy"]
"python3-flatbuffers": {"*": ["python3-flatbuffers"], "bionic": {"pip": {"packages": ["flatbuffers"]}}, "focal": {"pip": {"packages": ["flatbuffers"]}}}
"python3-fonttools": ["python3-fonttools"]
"python3-formant-pip": {"pip": {"packages": ["formant"]}}
"python3-fpdf2-pip": {"*": {"pip": {"packages": ["fpdf2"]}}, "noble": ["python3-fpdf"]}
"python3-freezegun": ["python3-freezegun"]
"python3-ftdi": {"*": ["python3-ftdi"], "focal": null}
"python3-ftdi1": ["python3-ftdi1"]
"python3-funcsigs": ["python3-funcsigs"]
"python3-future": ["python3-future"]
"python3-galois-pip": null
"python3-gdal": ["python3-gdal"]
"python3-gdown-pip": {"pip": {"packages": ["gdown"]}}
"python3-geographiclib": ["python3-geographiclib"]
"python3-geojson": ["python3-geojson"]
"python3-geomag-pip": {"pip": {"packages": ["geomag"]}}
"python3-geopandas": ["python3-geopandas"]
"python3-geopy": ["python3-geopy"]
"python3-gersemi-pip": null
"python3-gi": ["python3-gi"]
"python3-gi-cairo": ["python3-gi-cairo"]
"python3-git": ["python3-git"]
"python3-github": ["python3-github"]
"python3-gitlab": ["python3-gitlab"]
"python3-glpk-pip": {"pip": {"packages": ["glpk"]}}
"python3-gnupg": ["python3-gnupg"]
"python3-google-auth": ["python3-google-auth"]
"python3-google-auth-httplib2": {"*": ["python3-google-auth-httplib2"], "bionic": null}
"python3-google-auth-oauthlib": {"*": ["python3-google-auth-oauthlib"], "bionic": null, "focal": null}
"python3-google-cloud-firestore-pip": {"pip": {"packages": ["google-cloud-firestore"]}}
"python3-google-cloud-pubsub-pip": {"pip": {"packages": ["google-cloud-pubsub"]}}
"python3-google-cloud-secret-manager-pip": {"pip": {"packages": ["google-cloud-secret-manager"]}}
"python3-google-cloud-storage-pip": {"pip": {"packages": ["google-cloud-storage"]}}
"python3-google-cloud-texttospeech-pip": {"pip": {"packages": ["google-cloud-texttospeech"]}}
"python3-googleapi": ["python3-googleapi"]
"python3-gpiozero": {"*": ["python3-gpiozero"], "bionic": null}
"python3-gpxpy": ["python3-gpxpy"]
"python3-gql-pip": {"pip": {"packages": ["gql"]}}
"python3-graphviz": ["python3-graphviz"]
"python3-grip": ["grip"]
"python3-grpc-tools": {"*": ["python3-grpc-tools"], "bionic": null}
"python3-grpcio": {"*": ["python3-grpcio"], "bionic": null}
"python3-gtts": ["python3-gtts"]
"python3-gurobipy-pip": {"pip": {"packages": ["gurobipy"]}}
"python3-gymnasium-pip": {"*": {"pip": {"packages": ["gymnasium"]}}, "focal": null}
"python3-gymnasium-robotics-pip": {"*": {"pip": {"packages": ["gymnasium-robotics"]}}, "focal": null}
"python3-gz-math6": {"focal": ["python3-gz-math6"], "jammy": ["python3-gz-math6"]}
"python3-gz-math7": null
"python3-gz-sim6": {"focal": ["python3-gz-sim6"], "jammy": ["python3-gz-sim6"]}
"python3-gz-sim7": null
"python3-h5py": ["python3-h5py"]
"python3-helyos_agent_sdk-pip": null
"python3-hidapi": ["python3-hid"]
"python3-hidapi-cffi": ["python3-hidapi"]
"python3-httplib2": ["python3-httplib2"]
"python3-httpx": {"*": ["python3-httpx"], "focal": {"pip": {"packages": ["httpx"]}}}
"python3-huggingface-hub-pip": null
"python3-hydra-core-pip": null
"python3-hypothesis": ["python3-hypothesis"]
"python3-icecream": {"*": ["python3-icecream"], "focal": null}
"python3-ifcfg": {"bionic": ["python3-ifcfg"], "focal": ["python3-ifcfg"]}
"python3-ifm3dpy-pip": null
"python3-ignition-gazebo6": {"focal": ["python3-ignition-gazebo6"], "jammy": ["python3-ignition-gazebo6"]}
"python3-ignition-math6": {"focal": ["python3-ignition-math6"], "jammy": ["python3-ignition-math6"]}
"python3-ikpy-pip": null
"python3-imageio": ["python3-imageio"]
"python3-img2pdf": ["python3-img2pdf"]
"python3-importlib-metadata": {"*": ["python3-importlib-metadata"], "bionic": {"pip": {"packages": ["importlib-metadata"]}}}
"python3-importlib-resources": {"*": ["python3-minimal"], "bionic": {"pip": {"packages": ["importlib-resources"]}}}
"python3-imutils-pip": null
"python3-inflection": ["python3-inflection"]
"python3-inflection-pip": {"pip": {"packages": ["inflection"]}}
"python3-influxdb": ["python3-influxdb"]
"python3-influxdb-client-pip": {"pip": {"packages": ["influxdb-client"]}}
"python3-inject-pip": {"pip": {"packages": ["inject"]}}
"python3-inputimeout-pip": {"pip": {"packages": ["inputimeout"]}}
"python3-insightface-pip": {"pip": {"packages": ["insightface"]}}
"python3-interpreter": ["python3-minimal"]
"python3-intervals": {"*": ["python3-intervals"], "focal": null}
"python3-isaaclab-pip": null
"python3-isaacsim-all-pip": null
"python3-isaacsim-extscache-pip": null
"python3-isaacsim-rl-pip": null
"python3-isaacsim-ros-pip": null
"python3-isaacsim-ros2-pip": null
"python3-j1939-pip": {"pip": {"packages": ["j1939"]}}
"python3-jinja2": ["python3-jinja2"]
"python3-jmespath": ["python3-jmespath"]
"python3-joblib": ["python3-joblib"]
"python3-jraph-pip": {"pip": {"packages": ["jraph"]}}
"python3-json-stream-pip": null
"python3-json5": {"*": ["python3-json5"], "focal": null}
"python3-jsonpickle": ["python3-jsonpickle"]
"python3-jsonschema": ["python3-jsonschema"]
"python3-juliacall-pip": null
"python3-juliapkg-pip": null
"python3-junitparser": {"*": ["python3-junitparser"], "bionic": null}
"python3-jupyros-pip": {"pip": {"packages": ["jupyros"]}}
"python3-jwt": ["python3-jwt"]
"python3-kitchen": {"*": ["python3-kitchen"]}
"python3-kivy": ["python3-kivy"]
"python3-kiwisolver": {"*": ["python3-kiwisolver"], "bionic": {"pip": {"packages": ["kiwisolver"]}}}
"python3-kml2geojson-pip": {"pip": {"packages": ["kml2geojson"]}}
"python3-kornia-pip": null
"python3-lark-parser": {"*": ["python3-lark"], "bionic": ["python3-lark-parser"]}
"python3-lensfun": ["python3-lensfun"]
"python3-lgpio": {"*": ["python3-lgpio"], "focal": {"pip": {"packages": ["lgpio"]}}}
"python3-libgpiod": {"*": ["python3-libgpiod"], "bionic": null}
"python3-libtmux": ["python3-libtmux"]
"python3-lingua-franca-pip": {"*": {"pip": {"packages": ["lingua-franca"]}}, "noble": ["python3-lingua-franca"]}
"python3-lockfile": ["python3-lockfile"]
"python3-lttng": ["python3-lttng"]
"python3-luigi-pip": null
"python3-lxml": ["python3-lxml"]
"python3-magic": ["python3-magic"]
"python3-mako": ["python3-mako"]
"python3-mapbox-earcut-pip": {"*": {"pip": {"packages": ["mapbox-earcut"]}}, "noble": ["python3-mapbox-earcut"]}
"python3-mapnik": ["python3-mapnik"]
"python3-marisa": ["python3-marisa"]
"python3-markdown": ["python3-markdown"]
"python3-marshmallow": ["python3-marshmallow"]
"python3-marshmallow-dataclass-pip": {"*": {"pip": {"packages": ["marshmallow-dataclass"]}}, "noble": ["python3-marshmallow-dataclass"]}
"python3-matplotlib": ["python3-matplotlib"]
"python3-mavproxy-pip": {"pip": {"packages": ["MAVProxy"]}}
"python3-mccabe": ["python3-mccabe"]
"python3-mcp-pip": null
"python3-mechanize": {"*": ["python3-mechanize"], "bionic": null}
"python3-mediapipe-pip": {"pip": {"packages": ["mediapipe"]}}
"python3-meshio": ["python3-meshio"]
"python3-meson-pip": {"pip": {"packages": ["meson"]}}
"python3-minijinja": {"*": ["librust-minijinja-dev"], "focal": {"pip": {"packages": ["minijinja"]}}, "jammy": {"pip": {"packages": ["minijinja"]}}, "noble": {"pip": {"packages": ["minijinja"]}}}
"python3-minimalmodbus-pip": {"pip": {"packages": ["minimalmodbus"]}}
"python3-minio-pip": {"pip": {"packages": ["minio"]}}
"python3-mistune": ["python3-mistune"]
"python3-mlflow": {"pip": {"packages": ["mlflow"]}}
"python3-mock": ["python3-mock"]
"python3-mongomock": {"*": ["python3-mongomock"], "focal": {"pip": {"packages": ["mongomock"]}}, "jammy": {"pip": {"packages": ["mongomock"]}}}
"python3-moonraker-api-pip": {"pip": {"packages": ["moonraker-api"]}}
"python3-more-itertools": ["python3-more-itertools"]
"python3-moteus-pi3hat-pip": {"pip": {"packages": ["moteus-pi3hat"]}}
"python3-moteus-pip": {"pip": {"packages": ["moteus"]}}
"python3-motor-pip": {"pip": {"packages": ["motor"]}}
"python3-msgpack": ["python3-msgpack"]
"python3-msgpack-numpy": ["python3-msgpack-numpy"]
"python3-msk-pip": {"pip": {"packages": ["msk"]}}
"python3-msm-pip": {"pip": {"packages": ["msm"]}}
"python3-mss-pip": null
"python3-mujoco-mjx-pip": null
"python3-mujoco-pip": {"pip": {"packages": ["mujoco"]}}
"python3-multimethod-pip": {"pip": {"packages": ["multimethod"]}}
"python3-multipledispatch": {"*": ["python3-multipledispatch"], "focal": null}
"python3-munkres": ["python3-munkres"]
"python3-mycroft-messagebus-client-pip": {"pip": {"packages": ["mycroft-messagebus-client"]}}
"python3-mypy": ["python3-mypy"]
"python3-mysqldb": ["python3-mysqldb"]
"python3-myst-parser-pip": {"pip": {"packages": ["myst-parser"]}}
"python3-nanobind-pip": null
"python3-natsort": ["python3-natsort"]
"python3-nclib-pip": {"pip": {"packages": ["nclib"]}}
"python3-nep-pip": {"pip": {"packages": ["nep"]}}
"python3-nest-asyncio": {"*": ["python3-nest-asyncio"], "focal": null}
"python3-netcdf4": ["python3-netcdf4"]
"python3-netifaces": ["python3-netifaces"]
"python3-networkmanager": ["python3-networkmanager"]
"python3-networkx": ["python3-networkx"]
"python3-nlopt": {"*": ["python3-nlopt"], "bionic": null}
"python3-nmcli-pip": {"pip": {"depends": ["network-manager"], "packages": ["nmcli"]}}
"python3-noisereduce-pip": null
"python3-nose": ["python3-nose"]
"python3-nose-parameterized": ["python3-nose-parameterized"]
"python3-nose-yanc": ["python3-nose-yanc"]
"python3-ntplib": ["python3-ntplib"]
"python3-numba": ["python3-numba"]
"python3-numpy": ["python3-numpy"]
"python3-numpy-stl": {"*": ["python3-numpy-stl"]}
"python3-nuscenes-devkit-pip": {"pip": {"packages": ["nuscenes-devkit"]}}
"python3-nxt-python-pip": {"pip": {"packages": ["nxt-python"]}}
"python3-oauth2client": ["python3-oauth2client"]
"python3-obj2mjcf-pip": {"pip": {"packages": ["obj2mjcf"]}}
"python3-oct2py-pip": {"pip": {"packages": ["oct2py"]}}
"python3-odrive-pip": {"pip": {"packages": ["odrive"]}}
"python3-ollama-pip": {"pip": {"packages": ["ollama"]}}
"python3-omniorb": {"pip": {"packages": ["omniorb"]}}
"python3-onnxruntime-gpu-pip": {"pip": {"packages": ["onnxruntime-gpu"]}}
"python3-onnxruntime-openvino-pip": {"pip": {"packages": ["onnxruntime-openvino"]}}
"python3-onnxruntime-pip": {"pip": {"packages": ["onnxruntime"]}}
"python3-open-gopro-pip": null
"python3-open3d": {"*": ["python3-open3d"], "bionic": null, "focal": null, "noble": null}
"python3-open3d-pip": {"pip": {"packages": ["open3d"]}}
"python3-openai-pip": {"*": {"pip": {"packages": ["openai"]}}, "noble": ["python3-openai"]}
"python3-opencv": ["python3-opencv"]
"python3-opengen-pip": null
"python3-opengl": ["python3-opengl"]
"python3-openhsi-pip": {"pip": {"packages": ["openhsi"]}}
"python3-openpyxl": ["python3-openpyxl"]
"python3-opentelemetry-api-pip": null
"python3-opentelemetry-exporter-otlp-pip": null
"python3-opentelemetry-instrumentation-requests-pip": null
"python3-opentelemetry-instrumentation-sqlalchemy-pip": null
"python3-opentelemetry-sdk-pip": null
"python3-orjson": {"pip": {"packages": ["orjson"]}}
"python3-osrf-pycommon": ["python3-osrf-pycommon"]
"python3-overpy": ["python3-overpy"]
"python3-overrides": {"pip": {"packages": ["overrides"]}}
"python3-owlready2-pip": {"pip": {"packages": ["owlready2"]}}
"python3-owslib": ["python3-owslib"]
"python3-oxrdflib-pip": null
"python3-packaging": ["python3-packaging"]
"python3-padaos-pip": {"*": {"pip": {"packages": ["padaos"]}}, "jammy": ["python3-padaos"], "noble": ["python3-padaos"]}
"python3-padatious-pip": {"pip": {"packages": ["padatious"]}}
"python3-paho-mqtt": {"*": ["python3-paho-mqtt"]}
"python3-pandas": ["python3-pandas"]
"python3-papermill-pip": {"pip": {"packages": ["papermill"]}}
"python3-parameterized": ["python3-parameterized"]
"python3-paramiko": ["python3-paramiko"]
"python3-parse": ["python3-parse"]
"python3-pcg-gazebo-pip": {"pip": {"depends": ["libspatialindex-dev", "geos", "pybind11-dev"], "packages": ["pcg-gazebo"]}}
"python3-pep8": ["python3-pep8"]
"python3-pep8-naming": ["python3-pep8-naming"]
"python3-petact-pip": {"pip": {"packages": ["petact"]}}
"python3-pexpect": ["python3-pexpect"]
"python3-photutils-pip": {"pip": {"packages": ["photutils"]}}
"python3-pickleDB-pip": {"pip": {"packages": ["pickleDB"]}}
"python3-piexif": ["python3-piexif"]
"python3-pigpio": ["python3-pigpio"]
"python3-pika": ["python3-pika"]
"python3-pil": ["python3-pil"]
"python3-pil-imagetk": ["python3-pil.imagetk"]
"python3-pip": ["python3-pip"]
"python3-pipython-pip": null
"python3-pkg-resources": ["python3-pkg-resources"]
"python3-platformdirs": {"*": ["python3-platformdirs"], "focal": null}
"python3-playsound-pip": {"pip": {"packages": ["playsound"]}}
"python3-ply": ["python3-ply"]
"python3-plyfile-pip": null
"python3-pocketsphinx-pip": {"pip": {"packages": ["pocketsphinx"]}}
"python3-polling2-pip": {"pip": {"packages": ["polling2"]}}
"python3-posix-ipc": {"*": {"pip": ["posix-ipc"]}, "focal": ["python3-posix-ipc"], "jammy": ["python3-posix-ipc"]}
"python3-pqdict-pip": {"pip": {"packages": ["pqdict"]}}
"python3-pre-commit": {"*": ["pre-commit"], "bionic": {"pip": {"packages": ["pre-commit"]}}, "focal": {"pip": {"packages": ["pre-commit"]}}}
"python3-precise-runner-pip": {"pip": {"packages": ["precise-runner"]}}
"python3-prettytable": ["python3-prettytable"]
"python3-progressbar": ["python3-progressbar"]
"python3-prometheus-client": ["python3-prometheus-client"]
"python3-prompt-toolkit": ["python3-prompt-toolkit"]
"python3-protobuf": ["python3-protobuf"]
"python3-prusalinkpy-pip": null
"python3-psutil": ["python3-psutil"]
"python3-psycopg2": ["python3-psycopg2"]
"python3-py3exiv2-pip": {"pip": {"packages": ["py3exiv2"]}}
"python3-pyads-pip": {"pip": {"packages": ["pyads"]}}
"python3-pyassimp": {"*": ["python3-pyassimp"]}
"python3-pyaudio": ["python3-pyaudio"]
"python3-pybullet-pip": {"pip": {"packages": ["pybullet"]}}
"python3-pyclipper": ["python3-pyclipper"]
"python3-pycodestyle": ["python3-pycodestyle"]
"python3-pycryptodome": ["python3-pycryptodome"]
"python3-pydantic": {"*": ["python3-pydantic"], "bionic": {"pip": ["pydantic"]}}
"python3-pydantic-xml-pip": null
"python3-pydbus": ["python3-pydbus"]
"python3-pydot": ["python3-pydot"]
"python3-pydub": ["python3-pydub"]
"python3-pyee": ["python3-pyee"]
"python3-pyfirmata2-pip": null
"python3-pyftdi-pip": {"pip": {"packages": ["pyftdi"]}}
"python3-pyftpdlib": ["python3-pyftpdlib"]
"python3-pygame": {"*": ["python3-pygame"], "bionic": {"pip": ["pygame"]}}
"python3-pygeodesy-pip": null
"python3-pygit2": ["python3-pygit2"]
"python3-pygments": ["python3-pygments"]
"python3-pygnssutils-pip": null
"python3-pygraphviz": ["python3-pygraphviz"]
"python3-pyinotify": ["python3-pyinotify"]
"python3-pykdl": {"*": ["python3-pykdl"], "bionic": null}
"python3-pylatexenc": {"*": ["python3-pylatexenc"], "bionic": {"pip": {"packages": ["pylatexenc"]}}, "focal": {"pip": {"packages": ["pylatexenc"]}}}
"python3-pylibdmtx": {"*": ["python3-pylibdmtx"], "bionic": {"pip": {"packages": ["pylibdmtx"]}}, "focal": {"pip": {"packages": ["pylibdmtx"]}}}
"python3-pymap3d": {"*": ["python3-pymap3d"], "bionic": null, "focal": null}
"python3-pymavlink-pip": {"pip": {"packages": ["pymavlink"]}}
"python3-pymesh2-pip": {"pip": {"packages": ["pymesh2"]}}
"python3-pymodbus": {"*": ["python3-pymodbus"]}
"python3-pymodbus-pip": {"pip": {"packages": ["pymodbus"]}}
"python3-pymongo": ["python3-pymongo"]
"python3-pynmea2": ["python3-nmea2"]
"python3-pynmeagps-pip": {"pip": {"packages": ["pynmeagps"]}}
"python3-pynput": {"*": ["python3-pynput"], "focal": null}
"python3-pynvml": ["python3-pynvml"]
"python3-pyosmium": ["python3-pyosmium"]
"python3-pyotp": ["python3-pyotp"]
"python3-pyoxigraph-pip": null
"python3-pyparsing": ["python3-pyparsing"]
"python3-pypdf": {"bionic": {"pip": {"packages": ["pypdf"]}}, "focal": {"pip": {"packages": ["pypdf"]}}, "jammy": {"pip": {"packages": ["pypdf"]}}, "lunar": ["python3-pypdf"]}
"python3-pypng": {"*": ["python3-png"]}
"python3-pyproj": ["python3-pyproj"]
"python3-pypylon-pip": {"pip": {"packages": ["pypylon"]}}
"python3-pyqrcode": ["python3-pyqrcode"]
"python3-pyqt5": {"*": ["pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-sip-dev"], "resolute": ["python3-pyqt5"]}
"python3-pyqt5.qtquick": ["python3-pyqt5.qtquick"]
"python3-pyqt5.qtwebengine": ["python3-pyqt5.qtwebengine"]
"python3-pyqt6": {"*": ["python3-pyqt6"], "focal": null, "jammy": null}
"python3-pyqt6.qtmultimedia": {"*": ["python3-pyqt6.qtmultimedia"], "focal": null, "jammy": null}
"python3-pyqt6.qtwebengine": {"*": ["python3-pyqt6.qtwebengine"], "focal": {"pip": {"packages": ["PyQt6-WebEngine"]}}, "jammy": {"pip": {"packages": ["PyQt6-WebEngine"]}}}
"python3-pyqtdarktheme-pip": {"pip": {"packages": ["pyqtdarktheme"]}}
"python3-pyqtgraph": ["python3-pyqtgraph"]
"python3-pyrealsense2-pip": null
"python3-pyrender-pip": null
"python3-pyright-pip": null
"python3-pyro-ppl-pip": {"pip": {"packages": ["pyro-ppl"]}}
"python3-pyrobosim-pip": null
"python3-pyrr-pip": {"pip": {"packages": ["pyrr"]}}
"python3-pyside2": {"*": ["libpyside2-dev", "libshiboken2-dev", "python3-pyside2.qtcore", "python3-pyside2.qtgui", "python3-pyside2.qthelp", "python3-pyside2.qtnetwork", "python3-pyside2.qtprintsupport", "python3-pyside2.qtsvg", "python3-pyside2.qttest", "python3-pyside2.qtwidgets", "python3-pyside2.qtxml", "shiboken2"], "bionic": null}
"python3-pyside2.qtcore": ["python3-pyside2.qtcore"]
"python3-pyside2.qtgui": ["python3-pyside2.qtgui"]
"python3-pyside2.qtopengl": {"*": ["python3-pyside2.qtopengl"], "bionic": null}
"python3-pyside2.qtqml": ["python3-pyside2.qtqml"]
"python3-pyside2.qtquick": {"*": ["python3-pyside2.qtquick"], "bionic": null}
"python3-pyside2.qtuitools": {"*": ["python3-pyside2.qtuitools"], "bionic": null}
"python3-pyside2.qtwidgets": ["python3-pyside2.qtwidgets"]
"python3-pyside6": {"*": ["libpyside6-dev"], "focal": {"pip": {"packages": ["PySide6"]}}, "jammy": {"pip": {"packages": ["PySide6"]}}, "noble": {"pip": {"packages": ["PySide6"]}}}
"python3-pyside6.qtasyncio": {"*": ["python3-pyside6.qtasyncio"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtcharts": {"*": ["python3-pyside6.qtcharts"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtconcurrent": {"*": ["python3-pyside6.qtconcurrent"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtcore": {"*": ["python3-pyside6.qtcore"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtdatavisualization": {"*": ["python3-pyside6.qtdatavisualization"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtgui": {"*": ["python3-pyside6.qtgui"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtqml": {"*": ["python3-pyside6.qtqml"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qttest": {"*": ["python3-pyside6.qttest"], "focal": null, "jammy": null, "noble": null}
"python3-pyside6.qtwidgets": {"*": ["python3-pyside6.qtwidgets"], "focal": null, "jammy": null, "noble": null}
"python3-pysnmp": ["python3-pysnmp4"]
"python3-pysnmp-mibs": ["python3-pysnmp4-mibs"]
"python3-pystemd": {"*": ["python3-pystemd"], "bionic": {"pip": {"packages": ["pystemd"]}}}
"python3-pyswarms-pip": {"pip": {"packages": ["pyswarms"]}}
"python3-pytest": ["python3-pytest"]
"python3-pytest-asyncio": {"*": ["python3-pytest-asyncio"], "bionic": null}
"python3-pytest-benchmark": ["python3-pytest-benchmark"]
"python3-pytest-cov": ["python3-pytest-cov"]
"python3-pytest-dependency": {"*": ["python3-pytest-dependency"], "focal": null}
"python3-pytest-mock": ["python3-pytest-mock"]
"python3-pytest-order": {"*": ["python3-pytest-order"], "focal": null}
"python3-pytest-pylint": ["python3-pytest-pylint"]
"python3-pytest-ruff-pip": {"pip": {"packages": ["pytest-ruff"]}}
"python3-pytest-timeout": ["python3-pytest-timeout"]
"python3-pytest-xdist": ["python3-pytest-xdist"]
"python3-pytest-xvfb": ["python3-pytest-xvfb"]
"python3-python-snap7-pip": null
"python3-pytorch-pip": {"pip": {"packages": ["torch", "torchvision"]}}
"python3-pytransform3d-pip": null
"python3-pytrinamic-pip": {"pip": {"packages": ["pytrinamic"]}}
"python3-pyubx2-pip": null
"python3-pyudev": ["python3-pyudev"]
"python3-pyvista-pip": {"pip": {"packages": ["pyvista"]}}
"python3-pyxb-x-pip": null
"python3-pyxdg-pip": {"pip": {"packages": ["pyxdg"]}}
"python3-pyzbar": {"*": ["python3-pyzbar"], "focal": null}
"python3-qpsolvers-pip": {"pip": {"packages": ["qpsolvers"]}}
"python3-qrcode": ["python3-qrcode"]
"python3-qt-bindings": {"*": ["libpyside6-dev", "libshiboken6-dev", "pyqt6-dev", "python3-pyqt6", "python3-pyqt6.qtsvg", "python3-pyside6.qtsvg", "qt6-base-dev", "shiboken6", "python3-sipbuild", "python3-pyqtbuild", "pyqt6-dev-tools"], "focal": ["libpyside2-dev", "libshiboken2-dev", "pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-pyside2.qtsvg", "python3-sip-dev", "shiboken2"], "jammy": ["libpyside2-dev", "libshiboken2-dev", "pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-pyside2.qtsvg", "python3-sip-dev", "shiboken2", "python3-sipbuild"], "noble": ["libpyside2-dev", "libshiboken2-dev", "pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-pyside2.qtsvg", "python3-sip-dev", "qtbase5-dev", "shiboken2", "python3-sipbuild", "python3-pyqtbuild"]}
"python3-qt-material-pip": null
"python3-qt5-bindings": {"*": ["libpyside2-dev", "libshiboken2-dev", "pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-pyside2.qtsvg", "python3-sip-dev", "shiboken2"], "bionic": ["pyqt5-dev", "python3-pyqt5", "python3-pyqt5.qtsvg", "python3-sip-dev"]}
"python3-qt5-bindings-gl": ["python3-pyqt5.qtopengl"]
"python3-qt5-bindings-webkit": ["python3-pyqt5.qtwebkit"]
"python3-qtpy": ["python3-qtpy"]
"python3-questionary": {"*": ["python3-questionary"], "focal": {"pip": {"packages": ["questionary"]}}, "jammy": {"pip": {"packages": ["questionary"]}}}
"python3-quick2wire-api-pip": null
"python3-qwt": ["python3-qwt"]
"python3-qwt-pip": {"pip": {"packages": ["PythonQwt"]}}
"python3-rafcon-pip": {"pip": {"packages": ["rafcon"]}}
"python3-rapidfuzz-pip": {"pip": {"packages": ["rapidfuzz"]}}
"python3-rasterio": ["python3-rasterio"]
"python3-rdflib": ["python3-rdflib"]
"python3-reasonable-pip": null
"python3-redis": ["python3-redis"]
"python3-reduct-py-pip": null
"python3-reedsolo": {"*": ["python3-reedsolo"], "focal": {"pip": {"packages": ["reedsolo"]}}, "jammy": {"pip": {"packages": ["reedsolo"]}}}
"python3-reedsolo-pip": null
"python3-regex": ["python3-regex"]
"python3-reportlab": ["python3-reportlab"]
"python3-requests": ["python3-requests"]
"python3-requests-futures": ["python3-requests-futures"]
"python3-requests-oauthlib": ["python3-requests-oauthlib"]
"python3-requests-toolbelt": ["python3-requests-toolbelt"]
"python3-retrying": ["python3-retrying"]
"python3-rich": {"*": ["python3-rich"], "focal": {"pip": {"packages": ["rich"]}}}
"python3-river-pip": {"pip": {"packages": ["river"]}}
"python3-rmsd-pip": {"pip": {"packages": ["rmsd"]}}
"python3-robodk-pip": {"pip": {"packages": ["robodk"]}}
"python3-robotmem-pip": null
"python3-robyn-pip": null
"python3-rocker": ["python3-rocker"]
"python3-rosbags-pip": {"pip": {"packages": ["rosbags"]}}
"python3-rosdep": ["python3-rosdep"]
"python3-rosdep-modules": ["python3-rosdep-modules"]
"python3-rosdistro-modules": ["python3-rosdistro-modules"]
"python3-rosinstall-generator": ["python3-rosinstall-generator"]
"python3-rospkg": ["python3-rospkg"]
"python3-rospkg-modules": ["python3-rospkg-modules"]
"python3-rowan-pip": null
"python3-rsa": ["python3-rsa"]
"python3-rtree": ["python3-rtree"]
"python3-ruamel.yaml": ["python3-ruamel.yaml"]
"python3-ruff-pip": {"pip": {"packages": ["ruff"]}}
"python3-sb3-contrib-pip": null
"python3-sbp-pip": {"pip": {"packages": ["sbp"]}}
"python3-scapy": ["python3-scapy"]
"python3-schedule": ["python3-schedule"]
"python3-schema": ["python3-schema"]
"python3-scikit-sparse-pip": {"pip": {"depends": ["suitesparse"], "packages": ["scikit-sparse"]}}
"python3-scikit-spatial-pip": {"pip": {"packages": ["scikit-spatial"]}}
"python3-scipy": ["python3-scipy"]
"python3-scp": ["python3-scp"]
"python3-sdformat13": null
"python3-seaborn": ["python3-seaborn"]
"python3-segno": {"*": ["python3-segno"], "bionic": {"pip": {"packages": ["segno"]}}, "focal": {"pip": {"packages": ["segno"]}}}
"python3-selenium": ["python3-selenium"]
"python3-semantic-version": ["python3-semantic-version"]
"python3-semver": ["python3-semver"]
"python3-sense-emu-pip": {"pip": {"packages": ["sense-emu"]}}
"python3-sense-hat-pip": {"*": {"pip": {"packages": ["sense-hat"]}}, "jammy": ["python3-sense-hat"], "noble": ["python3-sense-hat"]}
"python3-serial": ["python3-serial"]
"python3-setproctitle": ["python3-setproctitle"]
"python3-setuptools": ["python3-setuptools"]
"python3-sexpdata": {"*": ["python3-sexpdata"], "bionic": {"pip": {"packages": ["sexpdata"]}}}
"python3-sh": ["python3-sh"]
"python3-shapely": ["python3-shapely"]
"python3-sila2-pip": null
"python3-sila2lib-pip": {"pip": {"packages": ["sila2lib"]}}
"python3-silero-vad-pip": null
"python3-simple-pid-pip": {"pip": {"packages": ["simple-pid"]}}
"python3-simplejpeg-pip": {"pip": {"packages": ["simplejpeg"]}}
"python3-simplejson": ["python3-simplejson"]
"python3-simplekml-pip": null
"python3-simplification-pip": {"pip": {"packages": ["simplification"]}}
"python3-singleton-pattern-decorator-pip": {"pip": {"packages": ["singleton-pattern-decorator"]}}
"python3-sip": ["python3-sip-dev"]
"python3-siphon-pip": {"pip": {"packages": ["siphon"]}}
"python3-six": ["python3-six"]
"python3-skimage": ["python3-skimage"]
"python3-sklearn": ["python3-sklearn"]
"python3-smbus": ["python3-smbus"]
"python3-smbus2": {"*": ["python3-smbus2"], "focal": null}
"python3-smbus2-pip": {"pip": {"packages": ["smbus2"]}}
"python3-smc-pip": {"pip": {"packages": ["smc"]}}
"python3-socketio": {"*": ["python3-socketio"], "bionic": null}
"python3-sortedcollections": ["python3-sortedcollections"]
"python3-sortedcollections-pip": {"pip": {"packages": ["sortedcollections"]}}
"python3-sounddevice-pip": {"pip": {"packages": ["sounddevice"]}}
"python3-soundfile": ["python3-soundfile"]
"python3-sparkfun-ublox-gps-pip": {"pip": {"packages": ["sparkfun-ublox-gps"]}}
"python3-sphinx": ["python3-sphinx"]
"python3-sphinx-argparse": ["python3-sphinx-argparse"]
"python3-sphinx-autoapi-pip": {"pip": {"packages": ["sphinx-autoapi"]}}
"python3-sphinx-copybutton": ["python3-sphinx-copybutton"]
"python3-sphinx-rtd-theme": ["python3-sphinx-rtd-theme"]
"python3-spidev-pip": {"*": {"pip": {"packages": ["spidev"]}}, "jammy": ["python3-spidev"], "noble": ["python3-spidev"]}
"python3-sqlalchemy": ["python3-sqlalchemy"]
"python3-sqlalchemy-utils": ["python3-sqlalchemy-utils"]
"python3-sqlite-utils-pip": {"pip": {"packages": ["sqlite-utils"]}}
"python3-sqlmodel": {"*": ["python3-sqlmodel"], "focal": {"pip": {"packages": ["sqlmodel"]}}, "jammy": {"pip": {"packages": ["sqlmodel"]}}}
"python3-squaternion-pip": {"pip": {"packages": ["squaternion"]}}
"python3-sshkeyboard-pip": {"pip": {"packages": ["sshkeyboard"]}}
"python3-sshtunnel": {"focal": ["python3-sshtunnel"], "jammy": ["python3-sshtunnel"]}
"python3-stable-baselines3-pip": {"pip": {"packages": ["stable-baselines3"]}}
"python3-staticmap-pip": {"pip": {"packages": ["staticmap"]}}
"python3-stonesoup-pip": {"pip": {"packages": ["stonesoup"]}}
"python3-streamlit-pip": null
"python3-streamz": {"*": ["python3-streamz"], "focal": {"pip": {"packages": ["streamz"]}}}
"python3-suas-interop-clients-pip": {"pip": {"packages": ["suas-interop-clients"]}}
"python3-supervision-pip": null
"python3-svg.path": ["python3-svg.path"]
"python3-svgpath2mpl-pip": null
"python3-sympy": ["python3-sympy"]
"python3-systemd": ["python3-systemd"]
"python3-sysv-ipc": ["python3-sysv-ipc"]
"python3-tables": ["python3-tables"]
"python3-tabulate": ["python3-tabulate"]
"python3-tactigon-gear-pip": null
"python3-tcr-roboclaw-pip": {"pip": {"packages": ["tcr-roboclaw"]}}
"python3-tensorboard-pip": null
"python3-tensorboardX-pip": {"pip": {"packages": ["tensorboardX"]}}
"python3-termcolor": ["python3-termcolor"]
"python3-texttable": ["python3-texttable"]
"python3-textual": {"*": ["python3-textual"], "focal": null}
"python3-textual-pip": null
"python3-textual-plotext-pip": null
"python3-textual-web-pip": null
"python3-thop-pip": {"pip": {"packages": ["thop"]}}
"python3-thriftpy": ["python3-thriftpy"]
"python3-tikzplotlib-pip": {"pip": {"packages": ["tikzplotlib"]}}
"python3-tilestache-pip": {"pip": {"packages": ["tilestache"]}}
"python3-timm-pip": {"pip": {"packages": ["timm"]}}
"python3-tinkerforge-pip": {"pip": {"packages": ["tinkerforge"]}}
"python3-tk": ["python3-tk"]
"python3-tkintermapview-pip": null
"python3-toml": ["python3-toml"]
"python3-toppra-pip": {"pip": {"packages": ["toppra"]}}
"python3-torch": {"*": ["python3-torch"], "bionic": null, "focal": null}
"python3-torch-geometric-pip": null
"python3-torchrl-pip": null
"python3-torchvision": {"*": ["python3-torchvision"], "bionic": null, "focal": null}
"python3-torchvision-pip": null
"python3-tornado": ["python3-tornado"]
"python3-touchlab-comm-py-pip": null
"python3-tqdm": {"*": ["python3-tqdm"]}
"python3-transformers-pip": {"pip": {"packages": ["transformers"]}}
"python3-transforms3d": {"*": ["python3-transforms3d"], "bionic": {"pip": {"packages": ["transforms3d"]}}, "focal": {"pip": {"packages": ["transforms3d"]}}}
"python3-transitions": ["python3-transitions"]
"python3-triangle-pip": {"pip": {"packages": ["triangle"]}}
"python3-trimesh-pip": {"pip": {"packages": ["trimesh"]}}
"python3-twilio": ["python3-twilio"]
"python3-twisted": ["python3-twisted"]
"python3-typeguard": {"*": ["python3-typeguard"], "bionic": {"pip": {"packages": ["typeguard"]}}}
"python3-typeguard-pip": {"pip": {"packages": ["typeguard"]}}
"python3-typer": {"*": ["python3-typer"], "focal": {"pip": {"packages": ["typer"]}}}
"python3-types-pyyaml": {"*": ["python3-typeshed"], "focal": {"pip": {"packages": ["types-pyyaml"]}}}
"python3-types-setuptools": {"*": ["python3-typeshed"], "focal": {"pip": {"packages": ["types-setuptools"]}}}
"python3-typing-extensions": {"*": ["python3-typing-extensions"], "bionic": {"pip": {"packages": ["typing-extensions"]}}}
"python3-tz": ["python3-tz"]
"python3-ubjson": {"*": ["python3-ubjson"]}
"python3-ujson": ["python3-ujson"]
"python3-ultralytics-pip": {"pip": {"packages": ["ultralytics"]}}
"python3-unidecode": ["python3-unidecode"]
"python3-unidiff": ["python3-unidiff"]
"python3-unified-planning-pip": null
"python3-urchin-pip": null
"python3-urdfpy-pip": {"pip": {"packages": ["urdfpy"]}}
"python3-urllib3": ["python3-urllib3"]
"python3-urwid": ["python3-urwid"]
"python3-usb": ["python3-usb"]
"python3-usd": null
"python3-utm": {"*": ["python3-utm"], "focal": null, "jammy": null}
"python3-uvicorn": {"*": ["python3-uvicorn"], "bionic": {"pip": {"packages": ["uvicorn"]}}}
"python3-uvloop": ["python3-uvloop"]
"python3-validators": {"*": ["python3-validators"], "focal": null}
"python3-vcstool": ["python3-vcstool"]
"python3-vedo-pip": {"pip": {"packages": ["vedo"]}}
"python3-venv": ["python3-venv"]
"python3-virtualserialports-pip": {"pip": {"packages": ["PyVirtualSerialPorts"]}}
"python3-voluptuous": ["python3-voluptuous"]
"python3-waitress": ["python3-waitress"]
"python3-wand": ["python3-wand"]
"python3-wandb-pip": null
"python3-watchdog": ["python3-watchdog"]
"python3-waymo-open-dataset-tf-2-6-0-pip": {"pip": {"packages": ["waymo-open-dataset-tf-2-6-0"]}}
"python3-weasyprint-pip": {"pip": {"packages": ["weasyprint"]}}
"python3-webargs": {"*": ["python3-webargs"], "bionic": {"pip": {"packages": ["webargs"]}}, "focal": {"pip": {"packages": ["webargs"]}}}
"python3-webpy": ["python3-webpy"]
"python3-websocket": ["python3-websocket"]
"python3-websockets": ["python3-websockets"]
"python3-werkzeug": ["python3-werkzeug"]
"python3-west-pip": {"pip": {"packages": ["west"]}}
"python3-wgconfig-pip": {"pip": {"packages": ["wgconfig"]}}
"python3-wheel": ["python3-wheel"]
"python3-whichcraft": ["python3-whichcraft"]
"python3-wrapt": ["python3-wrapt"]
"python3-wxgtk4.0": ["python3-wxgtk4.0"]
"python3-xdot": ["xdot"]
"python3-xlib": ["python3-xlib"]
"python3-xlsxwriter": ["python3-xlsxwriter"]
"python3-xmlschema": {"*": {"pip": {"packages": ["xmlschema"]}}, "jammy": ["python3-xmlschema"], "noble": ["python3-xmlschema"]}
"python3-xmltodict": ["python3-xmltodict"]
"python3-yaml": ["python3-yaml"]
"python3-yappi": {"*": ["python3-yappi"], "bionic": null}
"python3-yoctopuce-pip": {"pip": {"packages": ["yoctopuce"]}}
"python3-yolov5": {"pip": {"packages": ["yolov5"]}}
"python3-yourdfpy-pip": null
"python3-zeroconf": ["python3-zeroconf"]
"python3-zmq": ["python3-zmq"]
"python3-zxing-cpp": {"*": ["python3-zxing-cpp"], "focal": null, "jammy": null}
"qdarkstyle-pip": {"pip": ["qdarkstyle"]}
"quadprog-pip": {"pip": ["quadprog"]}
"rosbag-metadata-pip": {"pip": {"packages": ["rosbag-metadata"]}}
"roslibpy-pip": {"pip": {"packages": ["roslibpy"]}}
"rpy2": ["python-rpy2"]
"sphinxcontrib-bibtex-pip": {"pip": {"packages": ["sphinxcontrib-bibtex"]}}
"svgpathtools-pip": {"pip": {"packages": ["svgpathtools"]}}
"tilestache": ["tilestache"]
"uavcan-pip": {"pip": {"packages": ["uavcan"]}}
"urdf2webots-pip": {"pip": {"packages": ["urdf2webots"]}}
"virtualenv": ["virtualenv"]
"wxpython": {"*": ["python-wxgtk3.0"]}
"yapf": {"bionic": ["yapf"]}
"yapf3": {"*": ["yapf3"]}
"zulip-pip": {"pip": {"packages": ["zulip"]}}
