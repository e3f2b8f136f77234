# ros/rosdistro 8468e88ccd523427f9131e39d2af0938f1c298b2 (2026-08-22T10:22:07-07:00) rosdep/base.yaml: every key, its ubuntu rule only
"ace": ["libace-dev"]
"ack": {"*": ["ack"]}
"ack-grep": ["ack-grep"]
"acl": ["acl", "libacl1-dev"]
"acpi": ["acpi"]
"acpitool": null
"adwaita-icon-theme": ["adwaita-icon-theme"]
"alsa-oss": ["alsa-oss"]
"alsa-utils": ["alsa-utils"]
"ant": ["ant"]
"antlr": ["antlr", "libantlr-dev"]
"apache2": ["apache2"]
"apache2-mpm-prefork": ["apache2-mpm-prefork"]
"apparmor": ["apparmor"]
"apr": ["libapr1-dev", "libaprutil1-dev"]
"apt-transport-https": ["apt-transport-https"]
"aravis": {"*": ["libaravis-0.8-0", "aravis-tools"], "bionic": null, "focal": ["libaravis-0.6-0", "aravis-tools"]}
"aravis-dev": {"*": ["libaravis-dev"], "bionic": null}
"arduino-core": ["arduino-core"]
"arista": ["arista"]
"armadillo": ["libarmadillo-dev"]
"asio": ["libasio-dev"]
"assimp": {"*": ["libassimp-dev"]}
"assimp-dev": {"*": ["libassimp-dev"]}
"at": ["at"]
"at-spi2-core": ["at-spi2-core"]
"atlas": ["libatlas-base-dev"]
"autoconf": ["autoconf"]
"autoconf-archive": ["autoconf-archive"]
"automake": ["automake"]
"autopoint": ["autopoint"]
"autossh": ["autossh"]
"avahi-daemon": ["avahi-daemon"]
"avahi-utils": ["avahi-utils"]
"avr-libc": ["avr-libc"]
"avrdude": ["avrdude"]
"awscli": ["awscli"]
"babeltrace": ["babeltrace"]
"bandit": ["bandit"]
"bazaar": ["bzr"]
"beep": ["beep"]
"benchmark": {"*": ["libbenchmark-dev"]}
"binutils": ["binutils-dev"]
"bison": ["bison"]
"blender": ["blender"]
"bluez": ["bluez"]
"bluez-hcidump": null
"boost": ["libboost-all-dev"]
"box2d-dev": ["libbox2d-dev"]
"bullet": {"*": ["libbullet-dev"]}
"bullet-extras": ["libbullet-extras-dev"]
"bzip2": ["libbz2-dev"]
"ca-certificates": ["ca-certificates"]
"can-utils": ["can-utils"]
"cargo": ["cargo"]
"castxml": ["castxml"]
"catch2": {"*": ["catch2"], "focal": null}
"cbindgen": {"*": ["cbindgen"], "focal": null}
"cccc": ["cccc"]
"cdk": {"*": ["libcdk5t64"], "focal": ["libcdk5nc6"], "jammy": ["libcdk5nc6"]}
"cdk-dev": ["libcdk5-dev"]
"cgal": ["libcgal-dev"]
"cgal-qt5-dev": ["libcgal-qt5-dev"]
"chafa": ["chafa"]
"checkinstall": ["checkinstall"]
"chromedriver": ["chromium-chromedriver"]
"chromium-browser": ["chromium-browser"]
"chrony": ["chrony"]
"clang": ["clang"]
"clang-format": ["clang-format"]
"clang-tidy": {"*": ["clang-tidy"]}
"clangd": ["clangd"]
"cli11": {"*": ["libcli11-dev"], "focal": null}
"cmake": ["cmake"]
"coinor-libcbc-dev": ["coinor-libcbc-dev"]
"coinor-libcbc3": ["coinor-libcbc3"]
"coinor-libcgl-dev": ["coinor-libcgl-dev"]
"coinor-libclp-dev": ["coinor-libclp-dev"]
"coinor-libcoinutils-dev": ["coinor-libcoinutils-dev"]
"coinor-libipopt-dev": ["coinor-libipopt-dev"]
"coinor-libosi-dev": ["coinor-libosi-dev"]
"collada-dom": {"*": ["libcollada-dom2.4-dp-dev"]}
"collectd": ["collectd"]
"collectd-utils": ["collectd-utils"]
"comedi": ["libcomedi-dev"]
"coreutils": ["coreutils"]
"couchdb": ["couchdb"]
"cppad": ["cppad"]
"cppcheck": ["cppcheck"]
"cppunit": ["libcppunit-dev"]
"cpuburn": ["cpuburn"]
"crypto++": ["libcrypto++-dev"]
"curl": ["libcurl4-openssl-dev", "curl"]
"curlpp-dev": ["libcurlpp-dev"]
"cvs": ["cvs"]
"cwiid": {"*": ["libcwiid1t64"], "focal": ["libcwiid1"], "jammy": ["libcwiid1"]}
"cwiid-dev": ["libcwiid-dev"]
"daemontools": ["daemontools"]
"darknet": ["darknet"]
"dcraw": ["dcraw"]
"debhelper": ["debhelper"]
"debtree": ["debtree"]
"devilspie2": ["devilspie2"]
"devscripts": ["devscripts"]
"dfu-util": ["dfu-util"]
"dh-python": ["dh-python"]
"disper": ["disper"]
"dkms": ["dkms"]
"dnsmasq": ["dnsmasq"]
"docker-compose": ["docker-compose"]
"docker.io": ["docker.io"]
"doxygen": ["doxygen"]
"dpkg": ["dpkg"]
"dpkg-dev": ["dpkg-dev"]
"dvipng": ["dvipng"]
"e2fsprogs": ["e2fsprogs"]
"eclipse": {"karmic": ["eclipse", "eclipse-platform", "eclipse-rcp", "eclipse-pde"]}
"ed": ["ed"]
"edac-utils": ["edac-utils"]
"eigen": ["libeigen3-dev"]
"eigen2": ["libeigen2-dev"]
"emacs": ["emacs"]
"embree": {"*": ["libembree-dev"], "bionic": null}
"enblend": ["enblend"]
"enet": ["libenet-dev"]
"espeak": ["espeak"]
"ethtool": ["ethtool"]
"euslisp": {"jammy": ["euslisp"]}
"euslisp-dev": {"jammy": ["euslisp-dev"]}
"exfat-fuse": ["exfat-fuse"]
"exfat-utils": ["exfat-utils"]
"exiv2": ["exiv2"]
"f2c": ["f2c", "libf2c2", "libf2c2-dev"]
"fakeroot": ["fakeroot"]
"fcgi": ["libfcgi-dev", "libapache2-mod-fastcgi", "spawn-fcgi"]
"festival": ["festival", "festvox-kallpc16k"]
"festival-dev": ["festival-dev"]
"ffmpeg": {"*": ["ffmpeg", "libavcodec-dev", "libavformat-dev", "libavutil-dev", "libswscale-dev"]}
"ffmpeg-dev": {"*": ["libavcodec-dev", "libavdevice-dev", "libavfilter-dev", "libavformat-dev", "libavutil-dev", "libswresample-dev", "libswscale-dev"], "focal": ["libavcodec-dev", "libavdevice-dev", "libavfilter-dev", "libavformat-dev", "libavutil-dev", "libpostproc-dev", "libswresample-dev", "libswscale-dev"], "jammy": ["libavcodec-dev", "libavdevice-dev", "libavfilter-dev", "libavformat-dev", "libavutil-dev", "libpostproc-dev", "libswresample-dev", "libswscale-dev"], "noble": ["libavcodec-dev", "libavdevice-dev", "libavfilter-dev", "libavformat-dev", "libavutil-dev", "libpostproc-dev", "libswresample-dev", "libswscale-dev"]}
"ffmpeg2theora": ["ffmpeg2theora"]
"file": ["file"]
"filezilla": ["filezilla"]
"flac": ["flac"]
"flawfinder": ["flawfinder"]
"flex": ["flex"]
"flite": ["flite"]
"fltk": {"bionic": ["fluid", "libfltk1.3-dev"], "focal": ["fluid", "libfltk1.3-dev"]}
"fluid": ["fluid"]
"fluidsynth": ["fluidsynth"]
"fmt": ["libfmt-dev"]
"fonts-noto": ["fonts-noto"]
"fonts-roboto": ["fonts-roboto-hinted", "fonts-roboto-unhinted"]
"fping": ["fping"]
"freeimage": ["libfreeimage-dev"]
"freetype": ["libfreetype6"]
"fsharp": ["fsharp"]
"fswebcam": ["fswebcam"]
"ftdi-eeprom": ["ftdi-eeprom"]
"fxload": ["fxload"]
"fzf": ["fzf"]
"g++-10": {"focal": ["g++-10"], "jammy": ["g++-10"]}
"g++-5-arm-linux-gnueabihf": ["g++-5-arm-linux-gnueabihf"]
"g++-5-multilib": ["g++-5-multilib"]
"g++-multilib": ["g++-multilib"]
"g++-static": ["g++"]
"gamin": ["gamin"]
"gawk": ["gawk"]
"gazebo": {"bionic": ["gazebo9"], "focal": ["gazebo11"], "jammy": ["gazebo"]}
"gazebo11": {"focal": ["gazebo11"], "jammy": ["gazebo"]}
"gazebo5": ["gazebo5"]
"gazebo7": ["gazebo7"]
"gazebo9": {"bionic": ["gazebo9"]}
"gcc-arm-none-eabi": ["gcc-arm-none-eabi"]
"gcc-avr": ["gcc-avr"]
"gcc-multilib": ["gcc-multilib"]
"gcc-static": ["gcc"]
"gccxml": ["gccxml"]
"gcovr": ["gcovr"]
"gdal-bin": ["gdal-bin"]
"geographiclib": {"*": ["libgeographiclib-dev"], "focal": ["libgeographic-dev"], "jammy": ["libgeographic-dev"]}
"geographiclib-tools": ["geographiclib-tools"]
"geos": ["libgeos-dev"]
"gettext-base": ["gettext-base"]
"gforth": ["gforth"]
"gfortran": ["gfortran"]
"ghc": ["ghc"]
"gifsicle": ["gifsicle"]
"gimp": ["gimp"]
"git": ["git"]
"git-lfs": ["git-lfs"]
"gitg": ["gitg"]
"gitk": ["gitk"]
"gksu": ["gksu"]
"glc": null
"glpk": ["libglpk-dev"]
"glslang-dev": ["glslang-dev"]
"glslc": {"*": ["glslc"], "focal": null, "jammy": null}
"glut": ["freeglut3-dev"]
"gnat": ["gnat"]
"gnome-terminal": ["gnome-terminal"]
"gnuplot": ["gnuplot"]
"gnuplot-iostream": ["libgnuplot-iostream-dev"]
"gnuplot-x11": ["gnuplot-x11"]
"golang-go": ["golang-go"]
"google-mock": ["google-mock"]
"gpac": ["gpac"]
"gperf": ["gperf"]
"gperftools": ["google-perftools", "libgoogle-perftools-dev"]
"gpg-agent": {"*": ["gpg-agent"]}
"gphoto2": ["gphoto2"]
"gprbuild": ["gprbuild"]
"gpsd": ["gpsd"]
"gradle": ["gradle"]
"graphicsmagick": {"*": ["libgraphicsmagick++1-dev"], "jammy": ["libgraphicsmagick++1-dev", "graphicsmagick-libmagick-dev-compat"], "noble": ["libgraphicsmagick++1-dev", "graphicsmagick-libmagick-dev-compat"]}
"graphviz": ["graphviz"]
"graphviz-dev": ["libgraphviz-dev"]
"gringo": ["gringo"]
"gstreamer0.10-plugins-good": ["gstreamer0.10-plugins-good"]
"gstreamer0.10-plugins-ugly": null
"gstreamer0.10-pocketsphinx": ["gstreamer0.10-pocketsphinx"]
"gstreamer1.0": ["gstreamer1.0-tools", "libgstreamer1.0-0", "gir1.2-gstreamer-1.0"]
"gstreamer1.0-alsa": ["gstreamer1.0-alsa"]
"gstreamer1.0-gl": {"*": ["gstreamer1.0-gl"]}
"gstreamer1.0-libav": ["gstreamer1.0-libav"]
"gstreamer1.0-nice": ["gstreamer1.0-nice"]
"gstreamer1.0-plugins-bad": ["gstreamer1.0-plugins-bad"]
"gstreamer1.0-plugins-base": ["gstreamer1.0-plugins-base", "libgstreamer-plugins-base1.0-0", "gir1.2-gst-plugins-base-1.0"]
"gstreamer1.0-plugins-good": {"*": ["gstreamer1.0-plugins-good"], "jammy": ["gstreamer1.0-plugins-good", "libgstreamer-plugins-good1.0-0"], "noble": ["gstreamer1.0-plugins-good", "libgstreamer-plugins-good1.0-0"]}
"gstreamer1.0-plugins-ugly": ["gstreamer1.0-plugins-ugly"]
"gstreamer1.0-rtsp": ["gstreamer1.0-rtsp"]
"gstreamer1.0-tools": ["gstreamer1.0-tools"]
"gstreamer1.0-x": ["gstreamer1.0-x"]
"gtest": ["libgtest-dev"]
"gtk-doc-tools": ["gtk-doc-tools"]
"gtk2": ["libgtk2.0-dev"]
"gtk3": ["libgtk-3-dev"]
"gtk4": {"*": ["libgtk-4-dev"], "focal": null}
"gurumdds-2.6": {"bionic": ["gurumdds-2.6"], "focal": ["gurumdds-2.6"]}
"gurumdds-2.7": {"bionic": ["gurumdds-2.7"], "focal": ["gurumdds-2.7"]}
"gurumdds-2.8": {"bionic": ["gurumdds-2.8"], "focal": ["gurumdds-2.8"], "jammy": ["gurumdds-2.8"]}
"gurumdds-3.0": {"jammy": ["gurumdds-3.0"]}
"gurumdds-3.1": {"jammy": ["gurumdds-3.1"]}
"gurumdds-3.2": {"jammy": ["gurumdds-3.2"], "noble": ["gurumdds-3.2"]}
"gv": ["gv"]
"gz-citadel": {"focal": ["gz-citadel"]}
"gz-cmake2": {"focal": ["libgz-cmake2-dev"], "jammy": ["libgz-cmake2-dev"]}
"gz-cmake3": null
"gz-common3": {"focal": ["libgz-common3-dev"]}
"gz-common4": {"focal": ["libgz-common4-dev"], "jammy": ["libgz-common4-dev"]}
"gz-common5": null
"gz-fortress": {"focal": ["gz-fortress"], "jammy": ["gz-fortress"]}
"gz-fuel-tools4": {"focal": ["libgz-fuel-tools4-dev"]}
"gz-fuel-tools7": {"focal": ["libgz-fuel-tools7-dev"], "jammy": ["libgz-fuel-tools7-dev"]}
"gz-fuel-tools8": null
"gz-garden": null
"gz-gui3": {"focal": ["libgz-gui3-dev"]}
"gz-gui6": {"focal": ["libgz-gui6-dev"], "jammy": ["libgz-gui6-dev"]}
"gz-gui7": null
"gz-launch2": {"focal": ["libgz-launch2-dev"]}
"gz-launch5": {"focal": ["libgz-launch5-dev"], "jammy": ["libgz-launch5-dev"]}
"gz-launch6": null
"gz-math6": {"focal": ["libgz-math6-dev"], "jammy": ["libgz-math6-dev"]}
"gz-math6-eigen3": {"focal": ["libgz-math6-eigen3-dev"], "jammy": ["libgz-math6-eigen3-dev"]}
"gz-math7": null
"gz-math7-eigen3": null
"gz-msgs5": {"focal": ["libgz-msgs5-dev"]}
"gz-msgs8": {"focal": ["libgz-msgs8-dev"], "jammy": ["libgz-msgs8-dev"]}
"gz-msgs9": null
"gz-physics2": {"focal": ["libgz-physics2-dev"]}
"gz-physics5": {"focal": ["libgz-physics5-dev"], "jammy": ["libgz-physics5-dev"]}
"gz-physics6": null
"gz-plugin": {"focal": ["libgz-plugin-dev"], "jammy": ["libgz-plugin-dev"]}
"gz-plugin2": null
"gz-rendering3": {"focal": ["libgz-rendering3-dev"]}
"gz-rendering6": {"focal": ["libgz-rendering6-dev"], "jammy": ["libgz-rendering6-dev"]}
"gz-rendering7": null
"gz-sensors3": {"focal": ["libgz-sensors3-dev"]}
"gz-sensors6": {"focal": ["libgz-sensors6-dev"], "jammy": ["libgz-sensors6-dev"]}
"gz-sensors7": null
"gz-sim3": {"focal": ["libgz-sim3-dev"]}
"gz-sim6": {"focal": ["libgz-sim6-dev"], "jammy": ["libgz-sim6-dev"]}
"gz-sim6-plugins": {"focal": ["libgz-sim6-plugins"], "jammy": ["libgz-sim6-plugins"]}
"gz-sim7": null
"gz-sim7-plugins": null
"gz-tools": {"focal": ["libgz-tools-dev"], "jammy": ["libgz-tools-dev"]}
"gz-tools2": null
"gz-transport11": {"focal": ["libgz-transport11-dev"], "jammy": ["libgz-transport11-dev"]}
"gz-transport12": null
"gz-transport8": {"focal": ["libgz-transport8-dev"]}
"gz-utils1": {"focal": ["libgz-utils1-dev"], "jammy": ["libgz-utils1-dev"]}
"gz-utils1-cli": {"focal": ["libgz-utils1-cli-dev"], "jammy": ["libgz-utils1-cli-dev"]}
"gz-utils2": null
"gz-utils2-cli": null
"haproxy": ["haproxy"]
"hddtemp": {"*": null, "bionic": ["hddtemp"], "focal": ["hddtemp"]}
"hdf5": ["libhdf5-dev"]
"hdf5-tools": ["hdf5-tools"]
"hostapd": ["hostapd"]
"hostname": ["hostname"]
"htop": ["htop"]
"hugin-tools": ["hugin-tools"]
"i2c-tools": ["i2c-tools"]
"ifstat": ["ifstat"]
"ignition-citadel": {"focal": ["ignition-citadel"]}
"ignition-cmake2": {"focal": ["libignition-cmake2-dev"], "jammy": ["libignition-cmake2-dev"]}
"ignition-common3": {"focal": ["libignition-common3-dev"]}
"ignition-common4": {"focal": ["libignition-common4-dev"], "jammy": ["libignition-common4-dev"]}
"ignition-edifice": {"focal": ["ignition-edifice"]}
"ignition-fortress": {"focal": ["ignition-fortress"], "jammy": ["ignition-fortress"]}
"ignition-fuel-tools4": {"focal": ["libignition-fuel-tools4-dev"]}
"ignition-fuel-tools6": {"focal": ["libignition-fuel-tools6-dev"]}
"ignition-fuel-tools7": {"focal": ["libignition-fuel-tools7-dev"], "jammy": ["libignition-fuel-tools7-dev"]}
"ignition-gazebo3": {"focal": ["libignition-gazebo3-dev"]}
"ignition-gazebo5": {"focal": ["libignition-gazebo5-dev"]}
"ignition-gazebo5-plugins": {"focal": ["libignition-gazebo5-plugins"]}
"ignition-gazebo6": {"focal": ["libignition-gazebo6-dev"], "jammy": ["libignition-gazebo6-dev"]}
"ignition-gazebo6-plugins": {"focal": ["libignition-gazebo6-plugins"], "jammy": ["libignition-gazebo6-plugins"]}
"ignition-gui3": {"focal": ["libignition-gui3-dev"]}
"ignition-gui5": {"focal": ["libignition-gui5-dev"]}
"ignition-gui6": {"focal": ["libignition-gui6-dev"], "jammy": ["libignition-gui6-dev"]}
"ignition-launch2": {"focal": ["libignition-launch2-dev"]}
"ignition-launch4": {"focal": ["libignition-launch4-dev"]}
"ignition-launch5": {"focal": ["libignition-launch5-dev"], "jammy": ["libignition-launch5-dev"]}
"ignition-math6": {"focal": ["libignition-math6-dev"], "jammy": ["libignition-math6-dev"]}
"ignition-math6-eigen3": {"focal": ["libignition-math6-eigen3-dev"], "jammy": ["libignition-math6-eigen3-dev"]}
"ignition-msgs5": {"focal": ["libignition-msgs5-dev"]}
"ignition-msgs7": {"focal": ["libignition-msgs7-dev"]}
"ignition-msgs8": {"focal": ["libignition-msgs8-dev"], "jammy": ["libignition-msgs8-dev"]}
"ignition-physics2": {"focal": ["libignition-physics2-dev"]}
"ignition-physics4": {"focal": ["libignition-physics4-dev"]}
"ignition-physics5": {"focal": ["libignition-physics5-dev"], "jammy": ["libignition-physics5-dev"]}
"ignition-plugin": {"focal": ["libignition-plugin-dev"], "jammy": ["libignition-plugin-dev"]}
"ignition-rendering3": {"focal": ["libignition-rendering3-dev"]}
"ignition-rendering5": {"focal": ["libignition-rendering5-dev"]}
"ignition-rendering6": {"focal": ["libignition-rendering6-dev"], "jammy": ["libignition-rendering6-dev"]}
"ignition-sensors3": {"focal": ["libignition-sensors3-dev"]}
"ignition-sensors5": {"focal": ["libignition-sensors5-dev"]}
"ignition-sensors6": {"focal": ["libignition-sensors6-dev"], "jammy": ["libignition-sensors6-dev"]}
"ignition-tools": {"focal": ["libignition-tools-dev"], "jammy": ["libignition-tools-dev"]}
"ignition-transport10": {"focal": ["libignition-transport10-dev"]}
"ignition-transport11": {"focal": ["libignition-transport11-dev"], "jammy": ["libignition-transport11-dev"]}
"ignition-transport8": {"focal": ["libignition-transport8-dev"]}
"ignition-utils1": {"focal": ["libignition-utils1-dev"], "jammy": ["libignition-utils1-dev"]}
"ignition-utils1-cli": {"focal": ["libignition-utils1-cli-dev"], "jammy": ["libignition-utils1-cli-dev"]}
"imagemagick": ["imagemagick"]
"intel-opencl-icd": {"*": ["intel-opencl-icd"], "bionic": null}
"intltool": ["intltool"]
"inxi": ["inxi"]
"iperf": ["iperf"]
"ipmitool": ["ipmitool"]
"iproute2": ["iproute2"]
"iputils-ping": ["iputils-ping"]
"iw": ["iw"]
"iwyu": ["iwyu"]
"jack": ["libjack-jackd2-dev"]
"jasper": null
"java": ["default-jdk"]
"joystick": ["joystick"]
"jq": ["jq"]
"jskeus": {"jammy": ["jskeus"]}
"jskeus-dev": {"jammy": ["jskeus-dev"]}
"julius-voxforge": ["julius-voxforge"]
"jython": ["jython"]
"kakasi": ["kakasi"]
"kate": ["kate"]
"kgraphviewer": ["kgraphviewer"]
"konsole": ["konsole"]
"language-pack-de": ["language-pack-de"]
"language-pack-en": ["language-pack-en"]
"lcov": ["lcov"]
"lensfun": ["liblensfun1"]
"lensfun-dev": ["liblensfun-dev"]
"leveldb": ["libleveldb-dev"]
"lib32asound2": {"*": ["libasound2t64"], "focal": ["libasound2"], "jammy": ["libasound2"]}
"libabsl-dev": {"*": ["libabsl-dev"], "bionic": null, "focal": null}
"libadolc-dev": ["libadolc-dev"]
"libadwaita-dev": {"*": ["libadwaita-1-dev"], "focal": null}
"libaio-dev": ["libaio-dev"]
"libalglib-dev": ["libalglib-dev"]
"libann-dev": ["libann-dev"]
"libao-dev": ["libao-dev"]
"libapache2-mod-python": ["libapache2-mod-python"]
"libargparse-dev": {"*": ["libargparse-dev"], "focal": null, "jammy": null}
"libargtable2-dev": ["libargtable2-dev"]
"libaria": {"*": ["libaria-dev"]}
"libasound2-dev": ["libasound2-dev"]
"libatomic": ["libatomic1"]
"libav": {"*": null}
"libavahi-client-dev": ["libavahi-client-dev"]
"libavahi-core-dev": ["libavahi-core-dev"]
"libavdevice-dev": ["libavdevice-dev"]
"libb64-dev": ["libb64-dev"]
"libbackward-cpp-dev": {"*": ["libbackward-cpp-dev"], "bionic": null}
"libbdd-dev": ["libbdd-dev"]
"libbison-dev": null
"libblas-dev": ["libblas-dev"]
"libblosc-dev": ["libblosc-dev"]
"libbluetooth": ["libbluetooth3"]
"libbluetooth-dev": ["libbluetooth-dev"]
"libboost-atomic": {"bionic": ["libboost-atomic1.65.1"], "focal": ["libboost-atomic1.71.0"], "jammy": ["libboost-atomic1.74.0"], "noble": ["libboost-atomic1.83.0"], "resolute": ["libboost-atomic1.83.0"]}
"libboost-atomic-dev": ["libboost-atomic-dev"]
"libboost-chrono": {"bionic": ["libboost-chrono1.65.1"], "focal": ["libboost-chrono1.71.0"], "jammy": ["libboost-chrono1.74.0"], "noble": ["libboost-chrono1.83.0t64"], "resolute": ["libboost-chrono1.83.0t64"]}
"libboost-chrono-dev": ["libboost-chrono-dev"]
"libboost-coroutine": {"bionic": ["libboost-coroutine1.65.1"], "focal": ["libboost-coroutine1.71.0"], "jammy": ["libboost-coroutine1.74.0"], "noble": ["libboost-coroutine1.83.0"]}
"libboost-coroutine-dev": ["libboost-coroutine-dev"]
"libboost-date-time": {"bionic": ["libboost-date-time1.65.1"], "focal": ["libboost-date-time1.71.0"], "jammy": ["libboost-date-time1.74.0"], "noble": ["libboost-date-time1.83.0"], "resolute": ["libboost-date-time1.83.0"]}
"libboost-date-time-dev": ["libboost-date-time-dev"]
"libboost-dev": ["libboost-dev"]
"libboost-filesystem": {"bionic": ["libboost-filesystem1.65.1"], "focal": ["libboost-filesystem1.71.0"], "jammy": ["libboost-filesystem1.74.0"], "noble": ["libboost-filesystem1.83.0"], "resolute": ["libboost-filesystem1.83.0"]}
"libboost-filesystem-dev": ["libboost-filesystem-dev"]
"libboost-iostreams": {"bionic": ["libboost-iostreams1.65.1"], "focal": ["libboost-iostreams1.71.0"], "jammy": ["libboost-iostreams1.74.0"], "noble": ["libboost-iostreams1.83.0"]}
"libboost-iostreams-dev": ["libboost-iostreams-dev"]
"libboost-math": {"bionic": ["libboost-math1.65.1"], "focal": ["libboost-math1.71.0"], "jammy": ["libboost-math1.74.0"], "noble": ["libboost-math1.83.0"]}
"libboost-math-dev": ["libboost-math-dev"]
"libboost-numpy-dev": ["libboost-numpy-dev"]
"libboost-program-options": {"bionic": ["libboost-program-options1.65.1"], "focal": ["libboost-program-options1.71.0"], "jammy": ["libboost-program-options1.74.0"], "noble": ["libboost-program-options1.83.0"], "resolute": ["libboost-program-options1.83.0"]}
"libboost-program-options-dev": ["libboost-program-options-dev"]
"libboost-python": {"bionic": ["libboost-python1.65.1"], "focal": ["libboost-python1.71.0"], "jammy": ["libboost-python1.74.0"], "noble": ["libboost-python1.83.0"], "resolute": ["libboost-python1.83.0"]}
"libboost-python-dev": ["libboost-python-dev"]
"libboost-random": {"bionic": ["libboost-random1.65.1"], "focal": ["libboost-random1.71.0"], "jammy": ["libboost-random1.74.0"], "noble": ["libboost-random1.83.0"], "resolute": ["libboost-random1.83.0"]}
"libboost-random-dev": ["libboost-random-dev"]
"libboost-regex": {"bionic": ["libboost-regex1.65.1"], "focal": ["libboost-regex1.71.0"], "jammy": ["libboost-regex1.74.0"], "noble": ["libboost-regex1.83.0"], "resolute": ["libboost-regex1.83.0"]}
"libboost-regex-dev": ["libboost-regex-dev"]
"libboost-serialization": {"bionic": ["libboost-serialization1.65.1"], "focal": ["libboost-serialization1.71.0"], "jammy": ["libboost-serialization1.74.0"], "noble": ["libboost-serialization1.83.0"], "resolute": ["libboost-serialization1.83.0"]}
"libboost-serialization-dev": ["libboost-serialization-dev"]
"libboost-system": {"bionic": ["libboost-system1.65.1"], "focal": ["libboost-system1.71.0"], "jammy": ["libboost-system1.74.0"], "noble": ["libboost-system1.83.0"], "resolute": ["libboost-system1.83.0"]}
"libboost-system-dev": ["libboost-system-dev"]
"libboost-thread": {"bionic": ["libboost-thread1.65.1"], "focal": ["libboost-thread1.71.0"], "jammy": ["libboost-thread1.74.0"], "noble": ["libboost-thread1.83.0"], "resolute": ["libboost-thread1.83.0"]}
"libboost-thread-dev": ["libboost-thread-dev"]
"libboost-timer": {"bionic": ["libboost-timer1.65.1"], "focal": ["libboost-timer1.71.0"], "jammy": ["libboost-timer1.74.0"], "noble": ["libboost-timer1.83.0"]}
"libboost-timer-dev": ["libboost-timer-dev"]
"libbsd-dev": ["libbsd-dev"]
"libc++-dev": ["libc++-dev"]
"libcairo2-dev": ["libcairo2-dev"]
"libcap-dev": ["libcap-dev"]
"libcap-ng-dev": ["libcap-ng-dev"]
"libcap-ng0": ["libcap-ng0"]
"libcap2": ["libcap2"]
"libcap2-bin": ["libcap2-bin"]
"libccd-dev": ["libccd-dev"]
"libccid": ["libccid"]
"libcdd-dev": ["libcdd-dev"]
"libcegui-mk2-dev": ["libcegui-mk2-dev"]
"libcereal-dev": ["libcereal-dev"]
"libceres": {"focal": null, "jammy": ["libceres2"], "noble": ["libceres4t64"]}
"libceres-dev": ["libceres-dev"]
"libcgroup-dev": ["libcgroup-dev"]
"libclang-dev": ["libclang-dev"]
"libcoin60-dev": ["libcoin60-dev"]
"libcoin80-dev": {"*": ["libcoin-dev"], "bionic": ["libcoin80-dev"]}
"libconfig++-dev": ["libconfig++-dev"]
"libconfig-dev": ["libconfig-dev"]
"libconsole-bridge-dev": ["libconsole-bridge-dev"]
"libcos4-dev": ["libcos4-dev"]
"libcpp-httplib-dev": {"*": ["libcpp-httplib-dev"], "bionic": null, "focal": null}
"libcpprest-dev": ["libcpprest-dev"]
"libcunit-dev": ["libcunit1-dev"]
"libcurl": {"*": ["libcurl4t64"], "focal": ["libcurl4"], "jammy": ["libcurl4"]}
"libcurl-dev": ["libcurl4-openssl-dev"]
"libcxxopts-dev": {"*": ["libcxxopts-dev"], "focal": null}
"libdbus-dev": ["libdbus-1-dev"]
"libdc1394-dev": {"*": ["libdc1394-dev"], "bionic": ["libdc1394-22-dev"], "focal": ["libdc1394-22-dev"]}
"libdevil-dev": ["libdevil-dev"]
"libdlib-dev": {"*": ["libdlib-dev"]}
"libdmtx-dev": ["libdmtx-dev"]
"libdpkg-dev": ["libdpkg-dev"]
"libdraco-dev": {"*": ["libdraco-dev"], "focal": null}
"libdrm-dev": ["libdrm-dev"]
"libdw-dev": ["libdw-dev"]
"libdwarf-dev": ["libdwarf-dev"]
"libdxflib-dev": ["libdxflib-dev"]
"libedit": ["libedit2"]
"libedit-dev": ["libedit-dev"]
"libepoxy-dev": ["libepoxy-dev"]
"libesd0-dev": ["libesd0-dev"]
"libespeak-dev": ["libespeak-dev"]
"libespeak-ng1": ["libespeak-ng1"]
"libestools-dev": {"*": ["libestools-dev"]}
"libev-dev": ["libev-dev"]
"libevdev-dev": ["libevdev-dev"]
"libevent-dev": ["libevent-dev"]
"libexif": ["libexif12"]
"libexif-dev": ["libexif-dev"]
"libexiv2-dev": ["libexiv2-dev"]
"libexpat1-dev": ["libexpat1-dev"]
"libexpected-dev": ["libexpected-dev"]
"libext2fs-dev": ["libext2fs-dev"]
"libfccp-dev": ["libfccp-dev"]
"libfcl": {"*": ["libfcl0.7"], "focal": ["libfcl0.5"]}
"libfcl-dev": {"*": ["libfcl-dev"]}
"libffi-dev": ["libffi-dev"]
"libfftw3": ["libfftw3-3", "libfftw3-dev"]
"libfl-dev": ["libfl-dev"]
"libflac-dev": ["libflac-dev"]
"libflann": {"*": ["libflann1.9"]}
"libflann-dev": ["libflann-dev"]
"libflatbuffers-dev": ["libflatbuffers-dev"]
"libfltk-dev": ["libfltk1.3-dev"]
"libfontconfig1-dev": ["libfontconfig1-dev"]
"libfreeimage": ["libfreeimage3"]
"libfreeimage-dev": ["libfreeimage-dev"]
"libfreenect-dev": ["libfreenect-dev"]
"libfreetype-dev": {"*": ["libfreetype-dev"], "bionic": ["libfreetype6-dev"]}
"libfreetype6": ["libfreetype6"]
"libfreetype6-dev": ["libfreetype6-dev"]
"libftdi-dev": ["libftdi-dev"]
"libftdi1-dev": ["libftdi1-dev"]
"libftdipp-dev": {"bionic": ["libftdipp1-dev"]}
"libftgl-dev": ["libftgl-dev"]
"libfyaml-dev": {"*": ["libfyaml-dev"], "focal": null}
"libg2o-dev": {"*": ["libg2o-dev"], "focal": null, "jammy": null}
"libgazebo-dev": {"focal": ["libgazebo11-dev"], "jammy": ["libgazebo-dev"]}
"libgazebo11-dev": {"focal": ["libgazebo11-dev"], "jammy": ["libgazebo-dev"]}
"libgazebo5-dev": ["libgazebo5-dev"]
"libgazebo7-dev": ["libgazebo7-dev"]
"libgazebo9-dev": {"bionic": ["libgazebo9-dev"]}
"libgconf2": ["libgconf-2-4"]
"libgdal-dev": ["libgdal-dev"]
"libgeographiclib-dev": ["libgeographiclib-dev"]
"libgeos++-dev": ["libgeos++-dev"]
"libgeotiff-dev": ["libgeotiff-dev"]
"libgflags-dev": ["libgflags-dev"]
"libgfortran3": ["libgfortran3"]
"libgif-dev": ["libgif-dev"]
"libgirepository-dev": ["libgirepository1.0-dev"]
"libgit2-dev": ["libgit2-dev"]
"libglew-dev": ["libglew-dev"]
"libglfw3-dev": {"*": ["libglfw3-dev"]}
"libglib-dev": ["libglib2.0-dev", "libglib2.0-dev-bin"]
"libglm-dev": ["libglm-dev"]
"libglui-dev": ["libglui-dev"]
"libglw1-mesa": {"*": ["libglw1t64-mesa"], "focal": ["libglw1-mesa"], "jammy": ["libglw1-mesa"]}
"libgmock-dev": ["libgmock-dev"]
"libgmp": ["libgmp-dev"]
"libgnutls28-dev": ["libgnutls28-dev"]
"libgomp1": ["libgomp1"]
"libgoogle-glog-dev": ["libgoogle-glog-dev"]
"libgpgme-dev": {"*": ["libgpgme-dev"]}
"libgphoto-dev": {"*": ["libgphoto2-dev"]}
"libgpiod-dev": ["libgpiod-dev"]
"libgps": ["libgps-dev"]
"libgrpc": ["libgrpc++-dev"]
"libgsl": ["libgsl-dev"]
"libgstreamer-plugins-bad1.0-dev": ["libgstreamer-plugins-bad1.0-dev"]
"libgstreamer-plugins-base0.10-0": ["libgstreamer-plugins-base0.10-0"]
"libgstreamer-plugins-base0.10-dev": ["libgstreamer-plugins-base0.10-dev"]
"libgstreamer-plugins-base1.0-dev": ["libgstreamer-plugins-base1.0-dev"]
"libgstreamer0.10-0": ["libgstreamer0.10-0"]
"libgstreamer0.10-dev": ["libgstreamer0.10-dev"]
"libgstreamer1.0-dev": ["libgstreamer1.0-dev"]
"libgstrtspserver-1.0-0": ["libgstrtspserver-1.0-0"]
"libgstrtspserver-1.0-dev": ["libgstrtspserver-1.0-dev"]
"libgtest-dev": ["libgtest-dev"]
"libgtkmm": ["libgtkmm-2.4-dev"]
"libgtkmm3.0-dev": ["libgtkmm-3.0-dev"]
"libgts": ["libgts-dev"]
"libhal-dev": ["libhal-dev"]
"libhdf5-dev": ["libhdf5-dev"]
"libhidapi-dev": ["libhidapi-dev"]
"libhpptools-dev": ["libhpptools-dev"]
"libi2c-dev": ["libi2c-dev"]
"libicu-dev": ["libicu-dev"]
"libignition-common3": {"focal": ["libignition-common3"]}
"libignition-common4": {"focal": ["libignition-common4"]}
"libignition-fuel-tools4": {"focal": ["libignition-fuel-tools4"]}
"libignition-fuel-tools6": {"focal": ["libignition-fuel-tools6"]}
"libignition-gazebo3": {"focal": ["libignition-gazebo3"]}
"libignition-gazebo5": {"focal": ["libignition-gazebo5"]}
"libignition-gui3": {"focal": ["libignition-gui3"]}
"libignition-gui5": {"focal": ["libignition-gui5"]}
"libignition-launch2": {"focal": ["libignition-launch2"]}
"libignition-launch4": {"focal": ["libignition-launch4"]}
"libignition-math6": {"focal": ["libignition-math6"]}
"libignition-msgs5": {"focal": ["libignition-msgs5"]}
"libignition-msgs7": {"focal": ["libignition-msgs7"]}
"libignition-physics2": {"focal": ["libignition-physics2"]}
"libignition-physics4": {"focal": ["libignition-physics4"]}
"libignition-rendering3": {"focal": ["libignition-rendering3"]}
"libignition-rendering5": {"focal": ["libignition-rendering5"]}
"libignition-sensors3": {"focal": ["libignition-sensors3"]}
"libignition-sensors5": {"focal": ["libignition-sensors5"]}
"libignition-transport10": {"focal": ["libignition-transport10"]}
"libignition-transport8": {"focal": ["libignition-transport8"]}
"libignition-utils1": {"focal": ["libignition-utils1"]}
"libiio-dev": ["libiio-dev"]
"libimage-exiftool-perl": ["libimage-exiftool-perl"]
"libirrlicht-dev": ["libirrlicht-dev"]
"libiw-dev": ["libiw-dev"]
"libjack-dev": ["libjack-dev"]
"libjackson-json-java": ["libjackson-json-java"]
"libjansson-dev": ["libjansson-dev"]
"libjaxp1.3-java": null
"libjchart2d-java": ["libjchart2d-java"]
"libjpeg": ["libjpeg-dev"]
"libjson-c-dev": ["libjson-c-dev"]
"libjson-glib": ["libjson-glib-dev"]
"libjson-java": ["libjson-java"]
"libjson0-dev": ["libjson0-dev"]
"libjsoncpp": {"*": ["libjsoncpp26"], "bionic": ["libjsoncpp1"], "focal": ["libjsoncpp1"], "jammy": ["libjsoncpp25"], "noble": ["libjsoncpp25"]}
"libjsoncpp-dev": ["libjsoncpp-dev"]
"libjsonrpccpp-client0": {"*": ["libjsonrpccpp-client0t64"], "focal": ["libjsonrpccpp-client0"], "jammy": ["libjsonrpccpp-client0"]}
"libjsonrpccpp-common0": {"*": ["libjsonrpccpp-common0t64"], "focal": ["libjsonrpccpp-common0"], "jammy": ["libjsonrpccpp-common0"]}
"libjsonrpccpp-dev": ["libjsonrpccpp-dev"]
"libjsonrpccpp-server0": {"*": ["libjsonrpccpp-server0t64"], "focal": ["libjsonrpccpp-server0"], "jammy": ["libjsonrpccpp-server0"]}
"libjsonrpccpp-tools": ["libjsonrpccpp-tools"]
"libkdtree++-dev": ["libkdtree++-dev"]
"libkml-dev": ["libkml-dev"]
"liblapack-dev": ["liblapack-dev"]
"liblapacke-dev": ["liblapacke-dev"]
"liblcm": {"*": ["liblcm1"]}
"liblcm-dev": {"*": ["liblcm-dev"]}
"libleptonica-dev": ["libleptonica-dev"]
"liblinear-dev": ["liblinear-dev"]
"liblinphone-dev": ["liblinphone-dev"]
"liblmdb-dev": ["liblmdb-dev"]
"liblodepng-dev": {"*": ["liblodepng-dev"], "focal": null, "jammy": null}
"liblttng-ctl-dev": ["liblttng-ctl-dev"]
"liblttng-ust": {"*": ["liblttng-ust1t64"], "focal": null, "jammy": ["liblttng-ust1"]}
"liblttng-ust-dev": ["liblttng-ust-dev"]
"liblz4": ["liblz4-1"]
"liblz4-dev": ["liblz4-dev"]
"liblzma-dev": ["liblzma-dev"]
"libmagick": ["libmagick++-dev"]
"libmarble-dev": ["libmarble-dev"]
"libmbedtls-dev": ["libmbedtls-dev"]
"libmicrohttpd": ["libmicrohttpd-dev"]
"libmlpack-dev": ["libmlpack-dev"]
"libmm-glib-dev": ["libmm-glib-dev"]
"libmm-glib0": ["libmm-glib0"]
"libmnl-dev": ["libmnl-dev"]
"libmockito-java": ["libmockito-java"]
"libmodbus-dev": ["libmodbus-dev"]
"libmodbus5": ["libmodbus5"]
"libmongoc-1.0-0": {"*": ["libmongoc-1.0-0t64"], "focal": ["libmongoc-1.0-0"], "jammy": ["libmongoc-1.0-0"]}
"libmongoc-dev": ["libmongoc-dev"]
"libmongoclient-dev": ["libmongoclient-dev"]
"libmotif-dev": ["libmotif-dev"]
"libmp3lame-dev": ["libmp3lame-dev"]
"libmpg123-dev": ["libmpg123-dev"]
"libmpich-dev": ["libmpich-dev"]
"libmpich2-dev": ["libmpich2-dev"]
"libmsgsl-dev": ["libmsgsl-dev"]
"libmysql++-dev": ["libmysql++-dev"]
"libmysql++3v5": {"*": ["libmysql++3t64"], "focal": ["libmysql++3v5"], "jammy": ["libmysql++3v5"]}
"libmysqlclient-dev": ["libmysqlclient-dev"]
"libmysqlcppconn-dev": ["libmysqlcppconn-dev"]
"libnanoflann-dev": {"*": ["libnanoflann-dev"], "bionic": null, "focal": null}
"libnanopb-dev": {"*": ["libnanopb-dev"], "bionic": null}
"libnanovdb-dev": {"*": ["libnanovdb-dev"], "focal": null, "jammy": null}
"libncurses": ["libncurses6"]
"libncurses-dev": ["libncurses-dev"]
"libneon27-gnutls-dev": ["libneon27-gnutls-dev"]
"libnewmat10-dev": ["libnewmat10-dev"]
"libnl-3": ["libnl-3-200", "libnl-genl-3-200", "libnl-route-3-200"]
"libnl-3-dev": ["libnl-3-dev", "libnl-genl-3-dev", "libnl-route-3-dev"]
"libnl-dev": ["libnl-dev"]
"libnlopt-cxx-dev": {"*": ["libnlopt-cxx-dev"], "bionic": null}
"libnlopt-dev": ["libnlopt-dev"]
"libnlopt0": ["libnlopt0"]
"libnotify": ["libnotify-dev"]
"libnss3-dev": ["libnss3-dev"]
"liboctomap-dev": ["liboctomap-dev"]
"libogg": ["libogg-dev"]
"libogre": {"*": ["libogre-1.9.0t64"], "focal": ["libogre-1.9.0v5"], "jammy": ["libogre-1.9.0v5"]}
"libogre-1.12-dev": {"focal": ["libogre-1.12-dev"], "jammy": ["libogre-1.12-dev"]}
"libogre-dev": ["libogre-1.9-dev"]
"libogre1.12.10": {"jammy": ["libogre1.12.10"]}
"libois-dev": ["libois-dev"]
"libomp-dev": ["libomp-dev"]
"libopal-dev": ["libopal-dev"]
"libopen3d-dev": {"*": ["libopen3d-dev"], "bionic": null, "focal": null, "noble": null}
"libopenal-dev": ["libopenal-dev"]
"libopenblas-dev": ["libopenblas-dev"]
"libopencv-contrib-dev": ["libopencv-contrib-dev"]
"libopencv-core": {"jammy": ["libopencv-core4.5d"], "noble": ["libopencv-core406t64"], "resolute": ["libopencv-core410"]}
"libopencv-core-dev": ["libopencv-core-dev"]
"libopencv-dev": ["libopencv-dev"]
"libopencv-highgui": {"*": ["libopencv-highgui410"], "focal": null, "jammy": ["libopencv-highgui4.5d"], "noble": ["libopencv-highgui406t64"]}
"libopencv-imgcodecs": {"jammy": ["libopencv-imgcodecs4.5d"], "noble": ["libopencv-imgcodecs406t64"], "resolute": ["libopencv-imgcodecs410"]}
"libopencv-imgcodecs-dev": ["libopencv-imgcodecs-dev"]
"libopencv-imgproc": {"jammy": ["libopencv-imgproc4.5d"], "noble": ["libopencv-imgproc406t64"], "resolute": ["libopencv-imgproc410"]}
"libopencv-imgproc-dev": ["libopencv-imgproc-dev"]
"libopencv-videoio": {"*": ["libopencv-videoio410"], "focal": null, "jammy": ["libopencv-videoio4.5d"], "noble": ["libopencv-videoio406t64"]}
"libopenexr-dev": ["libopenexr-dev"]
"libopenni-dev": ["libopenni-dev"]
"libopenni-nite-dev": null
"libopenni-sensor-primesense-dev": ["libopenni-sensor-primesense-dev"]
"libopenni2-dev": ["libopenni2-dev"]
"libopenscenegraph": ["openscenegraph", "libopenscenegraph-dev"]
"libopensplice67": {"bionic": ["libopensplice67"]}
"libopensplice69": {"bionic": ["libopensplice69"]}
"libopenvdb": {"bionic": ["libopenvdb5.0"], "focal": ["libopenvdb6.2"], "jammy": ["libopenvdb8.1"], "noble": ["libopenvdb10.0t64"]}
"libopenvdb-dev": ["libopenvdb-dev", "libilmbase-dev"]
"libopus-dev": ["libopus-dev"]
"liborocos-bfl": {"*": ["liborocos-bfl0.8"], "bionic": null}
"liborocos-bfl-dev": ["liborocos-bfl-dev"]
"liborocos-kdl": {"*": ["liborocos-kdl1.5"], "bionic": ["liborocos-kdl1.3"], "focal": ["liborocos-kdl1.4"]}
"liborocos-kdl-dev": ["liborocos-kdl-dev"]
"libosmesa6-dev": ["libosmesa6-dev"]
"libpaho-mqtt": {"*": ["libpaho-mqtt1.3"], "bionic": null, "focal": null}
"libpaho-mqtt-dev": {"*": ["libpaho-mqtt-dev"], "bionic": null, "focal": null}
"libpaho-mqttpp": {"*": ["libpaho-mqttpp3-1"], "bionic": null, "focal": null}
"libpaho-mqttpp-dev": {"*": ["libpaho-mqttpp-dev"], "bionic": null, "focal": null}
"libpcap": ["libpcap0.8-dev"]
"libpcl-all": {"bionic": ["libpcl-apps1.8", "libpcl-common1.8", "libpcl-features1.8", "libpcl-filters1.8", "libpcl-io1.8", "libpcl-kdtree1.8", "libpcl-keypoints1.8", "libpcl-ml1.8", "libpcl-octree1.8", "libpcl-outofcore1.8", "libpcl-people1.8", "libpcl-recognition1.8", "libpcl-registration1.8", "libpcl-sample-consensus1.8", "libpcl-search1.8", "libpcl-segmentation1.8", "libpcl-stereo1.8", "libpcl-surface1.8", "libpcl-tracking1.8", "libpcl-visualization1.8"], "focal": ["libpcl-apps1.10", "libpcl-common1.10", "libpcl-features1.10", "libpcl-filters1.10", "libpcl-io1.10", "libpcl-kdtree1.10", "libpcl-keypoints1.10", "libpcl-ml1.10", "libpcl-octree1.10", "libpcl-outofcore1.10", "libpcl-people1.10", "libpcl-recognition1.10", "libpcl-registration1.10", "libpcl-sample-consensus1.10", "libpcl-search1.10", "libpcl-segmentation1.10", "libpcl-stereo1.10", "libpcl-surface1.10", "libpcl-tracking1.10", "libpcl-visualization1.10"], "jammy": ["libpcl-apps1.12", "libpcl-common1.12", "libpcl-features1.12", "libpcl-filters1.12", "libpcl-io1.12", "libpcl-kdtree1.12", "libpcl-keypoints1.12", "libpcl-ml1.12", "libpcl-octree1.12", "libpcl-outofcore1.12", "libpcl-people1.12", "libpcl-recognition1.12", "libpcl-registration1.12", "libpcl-sample-consensus1.12", "libpcl-search1.12", "libpcl-segmentation1.12", "libpcl-stereo1.12", "libpcl-surface1.12", "libpcl-tracking1.12", "libpcl-visualization1.12"], "noble": ["libpcl-apps1.14", "libpcl-common1.14", "libpcl-features1.14", "libpcl-filters1.14", "libpcl-io1.14", "libpcl-kdtree1.14", "libpcl-keypoints1.14", "libpcl-ml1.14", "libpcl-octree1.14", "libpcl-outofcore1.14", "libpcl-people1.14", "libpcl-recognition1.14", "libpcl-registration1.14", "libpcl-sample-consensus1.14", "libpcl-search1.14", "libpcl-segmentation1.14", "libpcl-stereo1.14", "libpcl-surface1.14", "libpcl-tracking1.14", "libpcl-visualization1.14"], "resolute": ["libpcl-apps1.15", "libpcl-common1.15", "libpcl-features1.15", "libpcl-filters1.15", "libpcl-io1.15", "libpcl-kdtree1.15", "libpcl-keypoints1.15", "libpcl-ml1.15", "libpcl-octree1.15", "libpcl-outofcore1.15", "libpcl-people1.15", "libpcl-recognition1.15", "libpcl-registration1.15", "libpcl-sample-consensus1.15", "libpcl-search1.15", "libpcl-segmentation1.15", "libpcl-stereo1.15", "libpcl-surface1.15", "libpcl-tracking1.15", "libpcl-visualization1.15"]}
"libpcl-all-dev": ["libpcl-dev"]
"libpcl-apps": {"bionic": ["libpcl-apps1.8"], "focal": ["libpcl-apps1.10"], "jammy": ["libpcl-apps1.12"], "noble": ["libpcl-apps1.14"], "resolute": ["libpcl-apps1.15"]}
"libpcl-common": {"bionic": ["libpcl-common1.8"], "focal": ["libpcl-common1.10"], "jammy": ["libpcl-common1.12"], "noble": ["libpcl-common1.14"], "resolute": ["libpcl-common1.15"]}
"libpcl-features": {"bionic": ["libpcl-features1.8"], "focal": ["libpcl-features1.10"], "jammy": ["libpcl-features1.12"], "noble": ["libpcl-features1.14"], "resolute": ["libpcl-features1.15"]}
"libpcl-filters": {"bionic": ["libpcl-filters1.8"], "focal": ["libpcl-filters1.10"], "jammy": ["libpcl-filters1.12"], "noble": ["libpcl-filters1.14"], "resolute": ["libpcl-filters1.15"]}
"libpcl-io": {"bionic": ["libpcl-io1.8"], "focal": ["libpcl-io1.10"], "jammy": ["libpcl-io1.12"], "noble": ["libpcl-io1.14"], "resolute": ["libpcl-io1.15"]}
"libpcl-kdtree": {"bionic": ["libpcl-kdtree1.8"], "focal": ["libpcl-kdtree1.10"], "jammy": ["libpcl-kdtree1.12"], "noble": ["libpcl-kdtree1.14"], "resolute": ["libpcl-kdtree1.15"]}
"libpcl-keypoints": {"bionic": ["libpcl-keypoints1.8"], "focal": ["libpcl-keypoints1.10"], "jammy": ["libpcl-keypoints1.12"], "noble": ["libpcl-keypoints1.14"], "resolute": ["libpcl-keypoints1.15"]}
"libpcl-ml": {"bionic": ["libpcl-ml1.8"], "focal": ["libpcl-ml1.10"], "jammy": ["libpcl-ml1.12"], "noble": ["libpcl-ml1.14"], "resolute": ["libpcl-ml1.15"]}
"libpcl-octree": {"bionic": ["libpcl-octree1.8"], "focal": ["libpcl-octree1.10"], "jammy": ["libpcl-octree1.12"], "noble": ["libpcl-octree1.14"], "resolute": ["libpcl-octree1.15"]}
"libpcl-outofcore": {"bionic": ["libpcl-outofcore1.8"], "focal": ["libpcl-outofcore1.10"], "jammy": ["libpcl-outofcore1.12"], "noble": ["libpcl-outofcore1.14"], "resolute": ["libpcl-outofcore1.15"]}
"libpcl-people": {"bionic": ["libpcl-people1.8"], "focal": ["libpcl-people1.10"], "jammy": ["libpcl-people1.12"], "noble": ["libpcl-people1.14"], "resolute": ["libpcl-people1.15"]}
"libpcl-recognition": {"bionic": ["libpcl-recognition1.8"], "focal": ["libpcl-recognition1.10"], "jammy": ["libpcl-recognition1.12"], "noble": ["libpcl-recognition1.14"], "resolute": ["libpcl-recognition1.15"]}
"libpcl-registration": {"bionic": ["libpcl-registration1.8"], "focal": ["libpcl-registration1.10"], "jammy": ["libpcl-registration1.12"], "noble": ["libpcl-registration1.14"], "resolute": ["libpcl-registration1.15"]}
"libpcl-sample-consensus": {"bionic": ["libpcl-sample-consensus1.8"], "focal": ["libpcl-sample-consensus1.10"], "jammy": ["libpcl-sample-consensus1.12"], "noble": ["libpcl-sample-consensus1.14"], "resolute": ["libpcl-sample-consensus1.15"]}
"libpcl-search": {"bionic": ["libpcl-search1.8"], "focal": ["libpcl-search1.10"], "jammy": ["libpcl-search1.12"], "noble": ["libpcl-search1.14"], "resolute": ["libpcl-search1.15"]}
"libpcl-segmentation": {"bionic": ["libpcl-segmentation1.8"], "focal": ["libpcl-segmentation1.10"], "jammy": ["libpcl-segmentation1.12"], "noble": ["libpcl-segmentation1.14"], "resolute": ["libpcl-segmentation1.15"]}
"libpcl-stereo": {"bionic": ["libpcl-stereo1.8"], "focal": ["libpcl-stereo1.10"], "jammy": ["libpcl-stereo1.12"], "noble": ["libpcl-stereo1.14"], "resolute": ["libpcl-stereo1.15"]}
"libpcl-surface": {"bionic": ["libpcl-surface1.8"], "focal": ["libpcl-surface1.10"], "jammy": ["libpcl-surface1.12"], "noble": ["libpcl-surface1.14"], "resolute": ["libpcl-surface1.15"]}
"libpcl-tracking": {"bionic": ["libpcl-tracking1.8"], "focal": ["libpcl-tracking1.10"], "jammy": ["libpcl-tracking1.12"], "noble": ["libpcl-tracking1.14"], "resolute": ["libpcl-tracking1.15"]}
"libpcl-visualization": {"bionic": ["libpcl-visualization1.8"], "focal": ["libpcl-visualization1.10"], "jammy": ["libpcl-visualization1.12"], "noble": ["libpcl-visualization1.14"], "resolute": ["libpcl-visualization1.15"]}
"libpcsclite-dev": ["libpcsclite-dev"]
"libpcsclite1": ["libpcsclite1"]
"libphonon": ["libphonon4"]
"libphonon-dev": ["libphonon-dev"]
"libpng++-dev": ["libpng++-dev"]
"libpng-dev": {"*": ["libpng-dev"]}
"libpng12-dev": ["libpng12-dev"]
"libpoco-dev": ["libpoco-dev"]
"libpocofoundation9": ["libpocofoundation9"]
"libpopt-dev": ["libpopt-dev"]
"libpq-dev": ["libpq-dev"]
"libpqxx": {"bionic": ["libpqxx-4.0v5"], "focal": ["libpqxx-6.4"], "jammy": ["libpqxx-6.4"], "noble": ["libpqxx-7.8t64"]}
"libpqxx-dev": ["libpqxx-dev"]
"libprocps-dev": ["libprocps-dev"]
"libprocps6": {"bionic": ["libprocps6"]}
"libpsl-dev": ["libpsl-dev"]
"libpt-dev": ["libpt-dev"]
"libpthread-stubs0-dev": ["libpthread-stubs0-dev"]
"libpulse-dev": ["libpulse-dev"]
"libqcustomplot-dev": ["libqcustomplot-dev"]
"libqd-dev": ["libqd-dev"]
"libqglviewer-dev-qt5": ["libqglviewer-dev-qt5"]
"libqglviewer-qt4": {"bionic": ["libqglviewer2-qt4"]}
"libqglviewer-qt4-dev": {"bionic": ["libqglviewer-dev-qt4"]}
"libqglviewer2-qt5": {"*": ["libqglviewer2-qt5t64"], "focal": ["libqglviewer2-qt5"], "jammy": ["libqglviewer2-qt5"]}
"libqhull": ["libqhull-dev"]
"libqmi-glib-dev": ["libqmi-glib-dev"]
"libqrencode": ["libqrencode3"]
"libqrencode-dev": ["libqrencode-dev"]
"libqt4": ["libqt4-dbus", "libqt4-network", "libqt4-script", "libqt4-test", "libqt4-xml", "libqtcore4"]
"libqt4-dev": ["libqt4-dev"]
"libqt4-opengl": ["libqt4-opengl"]
"libqt4-opengl-dev": ["libqt4-opengl-dev"]
"libqt4-sql-psql": ["libqt4-sql-psql"]
"libqt5-charts-dev": ["libqt5charts5-dev"]
"libqt5-concurrent": {"*": ["libqt5concurrent5t64"], "focal": ["libqt5concurrent5"], "jammy": ["libqt5concurrent5"]}
"libqt5-core": {"*": ["libqt5core5t64"], "focal": ["libqt5core5a"], "jammy": ["libqt5core5a"]}
"libqt5-datavisualization-dev": ["libqt5datavisualization5-dev"]
"libqt5-gstreamer-dev": ["libqt5gstreamer-dev"]
"libqt5-gui": {"*": ["libqt5gui5t64"], "focal": ["libqt5gui5"], "jammy": ["libqt5gui5"]}
"libqt5-multimedia": ["libqt5multimedia5"]
"libqt5-network": {"*": ["libqt5network5t64"], "focal": ["libqt5network5"], "jammy": ["libqt5network5"]}
"libqt5-opengl": {"*": ["libqt5opengl5t64"], "focal": ["libqt5opengl5"], "jammy": ["libqt5opengl5"]}
"libqt5-opengl-dev": ["libqt5opengl5-dev"]
"libqt5-printsupport": {"*": ["libqt5printsupport5t64"], "focal": ["libqt5printsupport5"], "jammy": ["libqt5printsupport5"]}
"libqt5-qml": ["libqt5qml5"]
"libqt5-quick": ["libqt5quick5"]
"libqt5-serialport": ["libqt5serialport5"]
"libqt5-serialport-dev": ["libqt5serialport5-dev"]
"libqt5-sql": {"*": ["libqt5sql5t64"], "focal": ["libqt5sql5"], "jammy": ["libqt5sql5"]}
"libqt5-svg": ["libqt5svg5"]
"libqt5-svg-dev": ["libqt5svg5-dev"]
"libqt5-websockets-dev": ["libqt5websockets5-dev"]
"libqt5-widgets": {"*": ["libqt5widgets5t64"], "focal": ["libqt5widgets5"], "jammy": ["libqt5widgets5"]}
"libqt5-xml": {"*": ["libqt5xml5t64"], "focal": ["libqt5xml5"], "jammy": ["libqt5xml5"]}
"libqt5multimedia5-plugins": ["libqt5multimedia5-plugins"]
"libqt5x11extras5-dev": ["libqt5x11extras5-dev"]
"libqt6-core": {"*": ["libqt6core6t64"], "focal": null, "jammy": ["libqt6core6"]}
"libqt6-gui": {"*": ["libqt6gui6"], "focal": null, "noble": ["libqt6gui6t64"]}
"libqt6-multimedia": {"*": ["libqt6multimedia6"], "focal": null}
"libqt6-opengl": {"*": ["libqt6opengl6"], "focal": null, "noble": ["libqt6opengl6t64"]}
"libqt6-opengl-dev": {"*": ["qt6-base-dev"], "focal": null}
"libqt6-qml": {"*": ["libqt6qml6"], "focal": null}
"libqt6-quick": {"*": ["libqt6quick6"], "focal": null}
"libqt6-websockets": {"*": ["libqt6websockets6"], "focal": null}
"libqt6-widgets": {"*": ["libqt6widgets6"], "focal": null, "noble": ["libqt6widgets6t64"]}
"libqt6bluetooth6": {"*": ["libqt6bluetooth6"], "focal": null}
"libqt6gui6t64": {"*": ["libqt6gui6"], "focal": null, "jammy": ["libqt6gui6"], "noble": ["libqt6gui6t64"]}
"libqt6opengl6t64": {"*": ["libqt6opengl6"], "focal": null, "jammy": ["libqt6opengl6"], "noble": ["libqt6opengl6t64"]}
"libqt6statemachine6": {"*": ["libqt6statemachine6"], "focal": null}
"libqt6svg6": {"*": ["libqt6svg6"], "focal": null}
"libqt6widgets6t64": {"*": ["libqt6widgets6"], "focal": null, "jammy": ["libqt6widgets6"], "noble": ["libqt6widgets6t64"]}
"libqtcore": {"*": ["libqt6core6t64"], "focal": null, "jammy": ["libqt5core5a"], "noble": ["libqt5core5t64"]}
"libqtgui": {"*": ["libqt6gui6"], "focal": null, "jammy": ["libqt5gui5"], "noble": ["libqt5gui5t64"]}
"libqtgui4": ["libqtgui4"]
"libqtopengl": {"*": ["libqt6opengl6"], "focal": null, "jammy": ["libqt5opengl5"], "noble": ["libqt5opengl5t64"]}
"libqtsvg": {"*": ["libqt6svg6"], "focal": null, "jammy": ["libqt5svg5"], "noble": ["libqt5svg5"], "resolute": ["libqt6svg6", "qt6-svg-plugins"]}
"libqtwebkit-dev": ["libqtwebkit-dev"]
"libqtwidgets": {"*": ["libqt6widgets6"], "focal": null, "jammy": ["libqt5widgets5"], "noble": ["libqt5widgets5t64"]}
"libquazip1-qt5-dev": {"*": ["libquazip1-qt5-dev"], "focal": ["libquazip5-dev"], "jammy": ["libquazip5-dev"]}
"libqwt-qt5-dev": {"*": ["libqwt-qt5-dev"]}
"libqwt5-qt4-dev": ["libqwt5-qt4-dev"]
"libqwt6": ["libqwt-dev"]
"libqwtplot3d-qt4-dev": ["libqwtplot3d-qt4-dev"]
"librabbitmq-dev": ["librabbitmq-dev"]
"librapidxml-dev": ["librapidxml-dev"]
"libraw1394": ["libraw1394-11"]
"libraw1394-dev": ["libraw1394-dev"]
"librdkafka-dev": ["librdkafka-dev"]
"libre2-dev": ["libre2-dev"]
"libreadline": ["libreadline-dev"]
"libreadline-dev": ["libreadline-dev"]
"libreadline-java": ["libreadline-java"]
"librocksdb-dev": ["librocksdb-dev"]
"librtaudio-dev": ["librtaudio-dev"]
"libsecp256k1-dev": ["libsecp256k1-dev"]
"libsensors4-dev": ["libsensors4-dev"]
"libserial-dev": ["libserial-dev"]
"libserialport-dev": ["libserialport-dev"]
"libshaderc-dev": {"*": ["libshaderc-dev"], "focal": null, "jammy": null}
"libsimage-dev": ["libsimage-dev"]
"libsimpleini-dev": ["libsimpleini-dev"]
"libsndfile1-dev": ["libsndfile1-dev"]
"libsocketcan-dev": ["libsocketcan-dev"]
"libsodium-dev": ["libsodium-dev"]
"libsoqt4-dev": ["libsoqt4-dev"]
"libsoundio-dev": ["libsoundio-dev"]
"libsoup-3.0-dev": {"*": ["libsoup-3.0-dev"], "focal": null}
"libsoup2-dev": ["libsoup2.4-dev"]
"libspatialindex-dev": ["libspatialindex-dev"]
"libspatialite": {"*": ["libsqlite3-mod-spatialite"]}
"libspnav-dev": ["libspnav-dev", "libx11-dev"]
"libsqlite3-dev": ["libsqlite3-dev"]
"libsrtp0-dev": ["libsrtp0-dev"]
"libssh-dev": ["libssh-dev"]
"libssh2": {"*": ["libssh2-1t64"], "focal": ["libssh2-1"], "jammy": ["libssh2-1"]}
"libssh2-dev": ["libssh2-1-dev"]
"libssl-dev": ["libssl-dev"]
"libstdc++5": ["libstdc++5"]
"libstdc++6": ["libstdc++6"]
"libsvm-dev": ["libsvm-dev"]
"libsvm3": ["libsvm3"]
"libsvn-dev": ["libsvn-dev"]
"libswscale-dev": ["libswscale-dev"]
"libsystemd-dev": {"*": ["libsystemd-dev"]}
"libtaskflow-cpp-dev": {"*": ["libtaskflow-cpp-dev"], "focal": null, "jammy": null}
"libtclap-dev": ["libtclap-dev"]
"libtesseract": ["libtesseract-dev"]
"libtheora": ["libtheora-dev"]
"libtiff-dev": ["libtiff-dev"]
"libtiff4-dev": ["libtiff4-dev"]
"libtins-dev": ["libtins-dev"]
"libtool": ["libtool", "libltdl-dev", "libtool-bin"]
"libttspico": {"*": ["libttspico-dev", "libttspico-data", "libttspico-utils", "libttspico0t64"], "focal": ["libttspico-dev", "libttspico-data", "libttspico-utils", "libttspico0"], "jammy": ["libttspico-dev", "libttspico-data", "libttspico-utils", "libttspico0"]}
"libturbojpeg": {"*": ["libturbojpeg0-dev"]}
"libtweeny-dev": ["libtweeny-dev"]
"libudev-dev": ["libudev-dev"]
"libunittest++": ["libunittest++-dev"]
"libunwind": {"*": ["libunwind8"]}
"libunwind-dev": {"*": ["libunwind-dev"]}
"liburdfdom-dev": ["liburdfdom-dev"]
"liburdfdom-headers-dev": ["liburdfdom-headers-dev"]
"liburdfdom-tools": ["liburdfdom-tools"]
"libusb": ["libusb-0.1-4"]
"libusb-1.0": ["libusb-1.0-0"]
"libusb-1.0-dev": ["libusb-1.0-0-dev"]
"libusb-dev": ["libusb-dev"]
"libuv-dev": {"bionic": ["libuv0.10-dev"]}
"libuv1-dev": ["libuv1-dev"]
"libuvc-dev": {"*": ["libuvc-dev"]}
"libv4l-dev": ["libv4l-dev"]
"libvlc": {"*": ["libvlc5", "vlc-bin"]}
"libvlc-dev": ["libvlc-dev"]
"libvlccore-dev": ["libvlccore-dev"]
"libvorbis-dev": ["libvorbis-dev"]
"libvpx-dev": ["libvpx-dev"]
"libvtk": {"*": ["libvtk7-dev"], "bionic": ["libvtk6-dev"]}
"libvtk-java": {"*": ["libvtk7-java"], "bionic": ["libvtk6-java"]}
"libvtk-qt": {"*": ["libvtk7-qt-dev"], "bionic": ["libvtk6-qt-dev"]}
"libvtk9-dev": {"*": ["libvtk9-dev"], "bionic": null, "focal": null}
"libvulkan-dev": {"*": ["libvulkan-dev"]}
"libwebp-dev": ["libwebp-dev"]
"libwebp-tools": ["webp"]
"libwebsocketpp-dev": ["libwebsocketpp-dev"]
"libwebsockets-dev": ["libwebsockets-dev"]
"libx11": ["libx11-dev"]
"libx11-dev": ["libx11-dev"]
"libx11-xcb-dev": ["libx11-xcb-dev"]
"libx264-dev": ["libx264-dev"]
"libxaw": ["libxaw7-dev"]
"libxcb-cursor0": ["libxcb-cursor0"]
"libxcb-randr0-dev": ["libxcb-randr0-dev"]
"libxcursor-dev": ["libxcursor-dev"]
"libxenomai-dev": ["libxenomai-dev"]
"libxext": ["libxext-dev"]
"libxft-dev": ["libxft-dev"]
"libxi-dev": ["libxi-dev"]
"libxinerama-dev": ["libxinerama-dev"]
"libxkbcommon-dev": ["libxkbcommon-dev"]
"libxml++-2.6": ["libxml++2.6-dev"]
"libxml2": ["libxml2-dev"]
"libxml2-utils": ["libxml2-utils"]
"libxmlrpc-c++": ["libxmlrpc-c++8-dev"]
"libxmu-dev": ["libxmu-dev"]
"libxrandr": ["libxrandr-dev"]
"libxslt": ["libxslt1-dev"]
"libxss1": ["libxss1"]
"libxt-dev": ["libxt-dev"]
"libxtst-dev": ["libxtst-dev"]
"libxxf86vm": ["libxxf86vm-dev"]
"libxxhash-dev": ["libxxhash-dev"]
"libyaml": ["libyaml-0-2"]
"libyaml-dev": ["libyaml-dev"]
"libyuv-dev": {"*": ["libyuv-dev"], "focal": null}
"libzip-dev": ["libzip-dev"]
"libzmq3-dev": {"*": ["libzmq3-dev", "cppzmq-dev"], "bionic": ["libzmq3-dev"], "focal": ["libzmq3-dev"], "jammy": ["libzmq3-dev"]}
"libzmqpp-dev": ["libzmqpp-dev"]
"libzmqpp3": ["libzmqpp3"]
"libzstd-dev": {"*": ["libzstd-dev"]}
"libzxing-dev": {"*": ["libzxing-dev"], "focal": ["libzxingcore-dev"], "jammy": ["libzxingcore-dev"]}
"light-locker": ["light-locker"]
"lighttpd": ["lighttpd"]
"lilypond": ["lilypond"]
"linphone": ["linphone"]
"linux-headers-generic": ["linux-headers-generic"]
"linux-kernel-headers": ["linux-libc-dev"]
"llvm": ["llvm"]
"llvm-7": {"bionic": ["llvm-7"], "focal": ["llvm-7"]}
"llvm-7-dev": {"bionic": ["llvm-7-dev"], "focal": ["llvm-7-dev"]}
"llvm-dev": ["llvm-dev"]
"lm-sensors": ["lm-sensors"]
"log4cplus": ["liblog4cplus-dev"]
"log4cxx": {"*": ["liblog4cxx-dev"]}
"lsb-release": ["lsb-release"]
"lttng-modules": ["lttng-modules-dkms"]
"lttng-tools": ["lttng-tools"]
"lua-dev": ["liblua5.1-0-dev"]
"lua5.2-dev": ["liblua5.2-dev"]
"lz4": ["liblz4-dev", "lz4"]
"m2r": {"*": ["m2r"], "bionic": null}
"m4": ["m4"]
"mapnik-utils": ["mapnik-utils"]
"matio": ["libmatio-dev"]
"maven": ["maven"]
"mayavi": ["mayavi2"]
"meld": ["meld"]
"mercurial": ["mercurial"]
"mesa-common-dev": ["mesa-common-dev"]
"mesa-utils": ["mesa-utils"]
"meshlab": ["meshlab"]
"mkdocs": {"bionic": ["mkdocs"]}
"mkdocs-bootstrap": {"bionic": ["mkdocs-bootstrap"]}
"mkdocs-bootswatch": {"bionic": ["mkdocs-bootswatch"]}
"modemmanager": ["modemmanager"]
"mongodb": {"bionic": ["mongodb"], "focal": ["mongodb"]}
"mongodb-dev": ["libmongoclient-dev"]
"mono-complete": ["mono-complete"]
"mono-devel": ["mono-devel"]
"mosquitto": ["mosquitto"]
"mosquitto-clients": ["mosquitto-clients"]
"mosquitto-dev": ["libmosquitto-dev"]
"mosquittopp-dev": ["libmosquittopp-dev"]
"mpfr": ["libmpfr-dev"]
"mpg123": ["mpg123"]
"mplayer": ["mplayer"]
"mrpt": ["libmrpt-dev"]
"msgpack": ["libmsgpack-dev"]
"msr-tools": ["msr-tools"]
"multistrap": ["multistrap"]
"muparser": ["libmuparser-dev"]
"nanobind-dev": {"*": ["nanobind-dev"], "focal": {"pip": {"packages": ["nanobind"]}}, "jammy": {"pip": {"packages": ["nanobind"]}}}
"nanoflann": {"*": ["libnanoflann-dev"], "bionic": null, "focal": null}
"nasm": ["nasm"]
"nbtscan": ["nbtscan"]
"net-tools": ["net-tools"]
"netcdf": ["libnetcdf-dev"]
"netpbm": ["libnetpbm10-dev"]
"network-manager": ["network-manager"]
"ninja-build": ["ninja-build"]
"nite-dev": ["nite-dev"]
"nkf": ["nkf"]
"nlohmann-json-dev": {"*": ["nlohmann-json3-dev"], "bionic": ["nlohmann-json-dev"]}
"nmap": ["nmap"]
"nodejs": ["nodejs"]
"nodejs-legacy": ["nodejs-legacy"]
"npm": ["npm"]
"ntp": ["ntp"]
"ntpdate": ["ntpdate"]
"nvidia-cg": ["nvidia-cg-toolkit"]
"nvidia-cuda": ["nvidia-cuda-toolkit"]
"nvidia-cuda-dev": ["nvidia-cuda-dev"]
"nvidia-cudnn": {"*": ["nvidia-cudnn"], "focal": null}
"ocl-icd-opencl-dev": ["ocl-icd-opencl-dev"]
"octave": ["octave"]
"odb": {"*": ["odb"]}
"omniidl": ["omniidl", "omniorb-idl"]
"omniorb": ["omniorb", "omniidl", "omniorb-idl", "omniorb-nameserver", "libomniorb4-dev"]
"opencascade": {"bionic": ["liboce-visualization-dev"], "focal": ["libocct-data-exchange-dev", "libocct-draw-dev"]}
"opencl-headers": ["opencl-headers"]
"opende": ["libode-dev"]
"opengl": ["libgl1-mesa-dev", "libglu1-mesa-dev"]
"openjdk-6-jdk": ["openjdk-6-jdk"]
"openmpi": []
"openni-dev": ["libopenni-dev"]
"openocd": ["openocd"]
"opensplice": null
"openssh-client": ["openssh-client"]
"openssh-server": ["openssh-server"]
"openssl": ["openssl"]
"optipng": ["optipng"]
"osm2pgsql": ["osm2pgsql"]
"osmium": ["libosmium2-dev"]
"pandoc": ["pandoc"]
"patchelf": ["patchelf"]
"pcre": ["libpcre3-dev"]
"pcre-dev": ["libpcre++-dev"]
"pcscd": ["pcscd"]
"phantomjs": ["phantomjs"]
"php": null
"pigz": ["pigz"]
"pkg-config": ["pkg-config"]
"pmccabe": ["pmccabe"]
"pmount": ["pmount"]
"pocketsphinx-bin": null
"polyclipping-dev": ["libpolyclipping-dev"]
"poppler-utils": ["poppler-utils"]
"portaudio": ["libportaudio-dev"]
"portaudio19-dev": ["portaudio19-dev"]
"postfix": ["postfix"]
"postgresql": ["postgresql", "postgresql-contrib"]
"postgresql-9.x-postgis": null
"postgresql-client": ["postgresql-client"]
"postgresql-postgis": {"bionic": ["postgresql-10-postgis-2.4", "postgresql-contrib", "postgresql-server-dev-all"], "focal": ["postgresql-12-postgis-3", "postgresql-contrib", "postgresql-server-dev-all"]}
"potrace": ["potrace"]
"powertop": ["powertop"]
"procps": ["procps"]
"proj": ["libproj-dev"]
"protobuf": {"bionic": ["libprotobuf10"], "focal": ["libprotobuf17"], "jammy": ["libprotobuf23"], "noble": ["libprotobuf32t64"], "resolute": ["libprotobuf32t64"]}
"protobuf-compiler-grpc": ["protobuf-compiler-grpc"]
"protobuf-dev": ["libprotobuf-dev", "protobuf-compiler", "libprotoc-dev"]
"ps-engine": ["ps-engine"]
"psmisc": ["psmisc"]
"pstoedit": ["pstoedit"]
"psutils": ["psutils"]
"pugixml-dev": ["libpugixml-dev"]
"pulseaudio-utils": ["pulseaudio-utils"]
"pybind11-dev": ["pybind11-dev"]
"pybind11-json-dev": {"*": ["pybind11-json-dev"], "focal": null}
"python-dev": {"*": ["python-dev"], "focal": ["python2-dev"]}
"qemu-user-static": ["qemu-user-static"]
"qhull-bin": ["qhull-bin"]
"qml-module-qt-labs-folderlistmodel": ["qml-module-qt-labs-folderlistmodel"]
"qml-module-qt-labs-platform": ["qml-module-qt-labs-platform"]
"qml-module-qt-labs-settings": ["qml-module-qt-labs-settings"]
"qml-module-qtcharts": ["qml-module-qtcharts"]
"qml-module-qtgraphicaleffects": ["qml-module-qtgraphicaleffects"]
"qml-module-qtlocation": ["qml-module-qtlocation"]
"qml-module-qtmultimedia": ["qml-module-qtmultimedia"]
"qml-module-qtpositioning": ["qml-module-qtpositioning"]
"qml-module-qtquick-controls": ["qml-module-qtquick-controls"]
"qml-module-qtquick-controls2": ["qml-module-qtquick-controls2"]
"qml-module-qtquick-dialogs": ["qml-module-qtquick-dialogs"]
"qml-module-qtquick-extras": ["qml-module-qtquick-extras"]
"qml-module-qtquick-layouts": ["qml-module-qtquick-layouts"]
"qml-module-qtquick-templates2": ["qml-module-qtquick-templates2"]
"qml-module-qtquick-window2": ["qml-module-qtquick-window2"]
"qml-module-qtquick2": ["qml-module-qtquick2"]
"qml6-module-qt-labs-folderlistmodel": {"*": ["qml6-module-qt-labs-folderlistmodel"], "focal": null}
"qml6-module-qt-labs-platform": {"*": ["qml6-module-qt-labs-platform"], "focal": null}
"qml6-module-qt-labs-qmlmodels": {"*": ["qml6-module-qt-labs-qmlmodels"], "focal": null}
"qml6-module-qt-labs-settings": {"*": ["qml6-module-qt-labs-settings"], "focal": null}
"qml6-module-qt5compat-graphicaleffects": {"*": ["qml6-module-qt5compat-graphicaleffects"], "focal": null}
"qml6-module-qtcharts": {"*": ["qml6-module-qtcharts"], "focal": null}
"qml6-module-qtcore": {"*": ["qml6-module-qtcore"], "focal": null}
"qml6-module-qtmultimedia": {"*": ["qml6-module-qtmultimedia"], "focal": null}
"qml6-module-qtpositioning": {"*": ["qml6-module-qtpositioning"], "focal": null}
"qml6-module-qtqml": {"*": ["qml6-module-qtqml"], "focal": null}
"qml6-module-qtqml-models": {"*": ["qml6-module-qtqml-models"], "focal": null}
"qml6-module-qtqml-workerscript": {"*": ["qml6-module-qtqml-workerscript"], "focal": null}
"qml6-module-qtquick": {"*": ["qml6-module-qtquick"], "focal": null}
"qml6-module-qtquick-controls": {"*": ["qml6-module-qtquick-controls"], "focal": null}
"qml6-module-qtquick-dialogs": {"*": ["qml6-module-qtquick-dialogs"], "focal": null}
"qml6-module-qtquick-layouts": {"*": ["qml6-module-qtquick-layouts"], "focal": null}
"qml6-module-qtquick-templates": {"*": ["qml6-module-qtquick-templates"], "focal": null}
"qml6-module-qtquick-window": {"*": ["qml6-module-qtquick-window"], "focal": null}
"qrencode": ["qrencode"]
"qt-base-dev": {"*": ["qt6-base-dev"], "focal": null, "jammy": ["qtbase5-dev"], "noble": ["qtbase5-dev"]}
"qt-svg-dev": {"*": ["qt6-svg-dev"], "focal": null, "jammy": ["libqt5svg5-dev"], "noble": ["libqt5svg5-dev"]}
"qt4-dev-tools": ["qt4-dev-tools"]
"qt4-linguist-tools": {"*": null, "bionic": ["qt4-linguist-tools"]}
"qt4-qmake": ["qt4-qmake"]
"qt5-image-formats-plugins": ["qt5-image-formats-plugins"]
"qt5-qmake": ["qt5-qmake"]
"qt6-5compat-dev": {"*": ["qt6-5compat-dev"], "focal": null, "jammy": ["libqt6core5compat6-dev"]}
"qt6-base-dev": {"*": ["qt6-base-dev"], "focal": null}
"qt6-base-private-dev": {"*": ["qt6-base-private-dev"], "focal": null}
"qt6-connectivity-dev": {"*": ["qt6-connectivity-dev"], "focal": null}
"qt6-declarative-dev": {"*": ["qt6-declarative-dev"], "focal": null}
"qt6-declarative-private-dev": {"*": ["qt6-declarative-private-dev"], "focal": null}
"qt6-multimedia-dev": {"*": ["qt6-multimedia-dev"], "focal": null}
"qt6-qmake": {"*": ["qmake6"], "focal": null}
"qt6-scxml-dev": {"*": ["qt6-scxml-dev"], "focal": null}
"qt6-svg-dev": {"*": ["qt6-svg-dev"], "focal": null, "jammy": null}
"qt6-tools-dev": {"*": ["qt6-tools-dev"], "focal": null}
"qt6-websockets-dev": {"*": ["qt6-websockets-dev"], "focal": null, "jammy": null}
"qtbase5-dev": ["qtbase5-dev"]
"qtbase5-private-dev": ["qtbase5-private-dev"]
"qtdeclarative5-dev": ["qtdeclarative5-dev"]
"qtmobility-dev": ["qtmobility-dev"]
"qtmultimedia5-dev": ["qtmultimedia5-dev"]
"qtpositioning5-dev": ["qtpositioning5-dev"]
"qtquickcontrols2-5-dev": ["qtquickcontrols2-5-dev"]
"qttools5-dev": ["qttools5-dev"]
"qttools5-dev-tools": ["qttools5-dev-tools"]
"qtwebengine5-dev": ["qtwebengine5-dev"]
"r-base": ["r-base"]
"r-base-dev": ["r-base-dev"]
"range-v3": {"*": ["librange-v3-dev"]}
"rapidjson-dev": ["rapidjson-dev"]
"rclone": ["rclone"]
"readline-dev": ["libreadline-dev"]
"recode": ["recode"]
"recordmydesktop": ["recordmydesktop"]
"redis-server": ["redis-server"]
"robin-map-dev": ["robin-map-dev"]
"robotino-api2": ["robotino-api2"]
"rsync": ["rsync"]
"rsyslog": ["rsyslog"]
"rt-tests": ["rt-tests"]
"rti-connext-dds-5.3.1": {"bionic": ["rti-connext-dds-5.3.1"], "focal": ["rti-connext-dds-5.3.1"]}
"rti-connext-dds-6.0.1": {"*": ["rti-connext-dds-6.0.1"], "bionic": null}
"rti-connext-dds-7.3.0": {"*": ["rti-connext-dds-7.3.0-ros"], "focal": null, "jammy": null}
"rti-connext-dds-7.7.0": {"*": ["rti-connext-dds-7.7.0-ros"], "focal": null, "jammy": null}
"rtklib": ["rtklib"]
"rtmidi": ["librtmidi-dev"]
"rustc": ["rustc"]
"sbcl": ["sbcl"]
"scons": ["scons"]
"screen": ["screen"]
"sdformat": {"bionic": ["libsdformat6-dev"], "focal": ["libsdformat9-dev"], "jammy": ["libsdformat-dev"]}
"sdformat11": {"focal": ["libsdformat11-dev"]}
"sdformat12": {"focal": ["libsdformat12-dev"], "jammy": ["libsdformat12-dev"]}
"sdformat13": null
"sdl": ["libsdl1.2-dev"]
"sdl-gfx": ["libsdl-gfx1.2-dev"]
"sdl-image": ["libsdl-image1.2-dev"]
"sdl-mixer": ["libsdl-mixer1.2-dev"]
"sdl-ttf": ["libsdl-ttf2.0-dev"]
"sdl2": ["libsdl2-dev"]
"sdl2-image": ["libsdl2-image-dev"]
"sdl2-mixer": ["libsdl2-mixer-dev"]
"sdl2-ttf": ["libsdl2-ttf-dev"]
"semgrep": {"pip": {"packages": ["semgrep"]}}
"setserial": ["setserial"]
"sfml-dev": ["libsfml-dev"]
"simde": {"*": ["libsimde-dev"], "bionic": null, "focal": null}
"sixad": ["sixad"]
"slime": ["slime"]
"smartmontools": ["smartmontools"]
"smbclient": ["smbclient"]
"snappy": ["libsnappy-dev"]
"socat": ["socat"]
"sound-theme-freedesktop": ["sound-theme-freedesktop"]
"sox": ["sox"]
"spacenavd": ["spacenavd"]
"sparsehash": ["libsparsehash-dev"]
"spatialite-bin": ["spatialite-bin"]
"spdlog": ["libspdlog-dev"]
"speech-dispatcher": ["speech-dispatcher"]
"speex": null
"spirv-headers": {"*": ["spirv-headers"], "bionic": null}
"spirv-tools": {"*": ["spirv-tools"], "bionic": null}
"sqlite3": ["sqlite3"]
"ssh-askpass": ["ssh-askpass"]
"ssh-askpass-gnome": ["ssh-askpass-gnome"]
"sshpass": ["sshpass"]
"stm32flash": ["stm32flash"]
"stress": ["stress"]
"stress-ng": ["stress-ng"]
"subversion": ["subversion"]
"suitesparse": ["libsuitesparse-dev"]
"supervisor": ["supervisor"]
"swi-prolog": ["swi-prolog"]
"swi-prolog-clib": null
"swi-prolog-http": null
"swi-prolog-java": ["swi-prolog-java"]
"swi-prolog-odbc": ["swi-prolog-odbc"]
"swi-prolog-semweb": null
"swi-prolog-sgml": null
"swi-prolog-xpce": null
"swig": ["swig"]
"swig-wx": null
"sysbench": ["sysbench"]
"sysstat": ["sysstat"]
"systemd": ["systemd"]
"tango-icon-theme": ["tango-icon-theme"]
"tap-plugins": null
"tar": ["libtar-dev"]
"tbb": ["libtbb-dev"]
"tcsh": ["tcsh"]
"terminator": ["terminator"]
"tesseract-ocr": ["tesseract-ocr"]
"tesseract-ocr-jpn": ["tesseract-ocr-jpn"]
"texlive-fonts-extra": ["texlive-fonts-extra"]
"texlive-fonts-recommended": ["texlive-fonts-recommended"]
"texlive-full": ["texlive-full"]
"texlive-latex-base": ["texlive-latex-base"]
"texlive-latex-extra": ["texlive-latex-extra"]
"texlive-latex-recommended": ["texlive-latex-recommended"]
"texmaker": ["texmaker"]
"tftp-hpa": ["tftp-hpa"]
"tiled": ["tiled"]
"time": ["time"]
"tinyxml": ["libtinyxml-dev"]
"tinyxml2": ["libtinyxml2-dev"]
"tix": ["tix"]
"tmux": ["tmux"]
"touchegg": ["touchegg"]
"trang": ["trang"]
"tree": ["tree"]
"tshark": ["tshark"]
"ttf-kochi-gothic": ["ttf-kochi-gothic"]
"ttf-kochi-mincho": ["ttf-kochi-mincho"]
"ttf-mscorefonts-installer": null
"ttf-sazanami-gothic": ["ttf-sazanami-gothic"]
"ttf-sazanami-mincho": ["ttf-sazanami-mincho"]
"udev": ["udev"]
"udhcpc": ["udhcpc"]
"uhubctl": ["uhubctl"]
"unclutter": ["unclutter"]
"uncrustify": ["uncrustify"]
"unison": ["unison"]
"unison-gui": ["unison-gtk"]
"unoconv": ["unoconv"]
"unrar": ["unrar"]
"unzip": ["unzip"]
"usbutils": ["usbutils"]
"util-linux": {"*": ["util-linux"], "bionic": ["setpriv", "util-linux"]}
"uuid": ["uuid-dev"]
"uvcdynctrl": ["uvcdynctrl"]
"v4l-utils": ["v4l-utils"]
"valgrind": ["valgrind"]
"vim": ["vim"]
"vlc": ["vlc"]
"vorbis-tools": ["vorbis-tools"]
"wayland": ["libwayland-client0", "libwayland-cursor0", "libwayland-egl1"]
"wayland-dev": ["libwayland-dev", "wayland-protocols"]
"websockify": ["websockify"]
"wget": ["wget"]
"wireguard": {"*": ["wireguard"], "bionic": null}
"wireless-tools": ["wireless-tools"]
"wireshark": ["wireshark"]
"wireshark-common": ["wireshark-common"]
"wkhtmltopdf": ["wkhtmltopdf"]
"wmctrl": ["wmctrl"]
"workrave": ["workrave", "workrave-data"]
"wx-common": ["wx-common"]
"wxwidgets": {"*": ["libwxgtk3.2-dev"], "bionic": ["libwxgtk3.0-dev"], "focal": ["libwxgtk3.0-gtk3-dev"], "jammy": ["libwxgtk3.0-gtk3-dev"]}
"x11proto-dri2-dev": ["x11proto-dri2-dev"]
"x11proto-gl-dev": ["x11proto-gl-dev"]
"x11proto-print-dev": ["x11proto-print-dev"]
"xclip": ["xclip"]
"xdg-utils": ["xdg-utils"]
"xdotool": ["xdotool"]
"xerces": ["libxerces-c-dev"]
"xfont-server": null
"xfonts-100dpi": ["xfonts-100dpi"]
"xfonts-75dpi": ["xfonts-75dpi"]
"xpath-perl": ["libxml-xpath-perl"]
"xsimd": {"*": ["libxsimd-dev"], "bionic": null, "focal": null}
"xsltproc": ["xsltproc"]
"xtensor": {"*": ["libxtensor-dev"], "focal": null}
"xterm": ["xterm"]
"xulrunner-1.9.2": {"karmic": ["xulrunner-1.9.2"]}
"xulrunner-dev": ["libv8-dev"]
"xvfb": ["xvfb"]
"xz-utils": ["xz-utils"]
"yaml": ["libyaml-dev"]
"yaml-cpp": ["libyaml-cpp-dev"]
"yamllint": ["yamllint"]
"yarn": {"*": ["yarnpkg"], "bionic": null}
"yasm": ["yasm"]
"zbar": ["libzbar-dev"]
"zenity": ["zenity"]
"zeromq3": ["libzmq5"]
"zip": ["zip"]
"zlib": ["zlib1g-dev"]
"zsh": ["zsh"]
"zziplib": ["libzzip-dev"]
