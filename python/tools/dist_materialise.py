"""meson dist script: make the sdist self-contained.

In the git tree python/subprojects/liberd is a symbolic link to the
repository root and python/LICENSE one to ../LICENSE; an sdist holds only
python/, so both are replaced here by the committed files they point at
(the parts of the repository the library's build reads).
"""
import io
import os
import subprocess
import tarfile

dist = os.environ["MESON_PROJECT_DIST_ROOT"]
src = os.environ["MESON_PROJECT_SOURCE_ROOT"]
root = os.path.realpath(os.path.join(src, "subprojects", "liberd"))

# What the repository root's meson.build reads when it is a subproject.
PATHS = ["meson.build", "meson_options.txt", "LICENSE", "README.md", "include", "lib"]

sub = os.path.join(dist, "subprojects", "liberd")
if os.path.islink(sub) or os.path.isfile(sub):
    os.unlink(sub)
os.makedirs(sub, exist_ok=True)
archive = subprocess.run(["git", "archive", "--format=tar", "HEAD", "--"] + PATHS,
                         cwd=root, check=True, stdout=subprocess.PIPE).stdout
with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
    if hasattr(tarfile, "data_filter"):  # Python >= 3.12 and recent 3.9-3.11
        tar.extractall(sub, filter="data")
    else:
        tar.extractall(sub)

lic = os.path.join(dist, "LICENSE")
if os.path.islink(lic):
    os.unlink(lic)
    with open(os.path.join(sub, "LICENSE"), "rb") as f, open(lic, "wb") as g:
        g.write(f.read())
