#!/usr/bin/env python3
"""Installed-consumer test: install liberd into a temporary DESTDIR, then
build tests/abi/consumer.c the way a user would, with nothing but
`pkg-config --cflags --libs liberd` (PKG_CONFIG_SYSROOT_DIR points at the
DESTDIR), and run it: once linked to the shared library, once statically
(`pkg-config --static`, which also proves the .pc lists every private
dependency).

Usage: install_consumer.py MESON BUILD_DIR CONSUMER_C VERSION SANITIZE CC...
SANITIZE is the b_sanitize value ('none' or e.g. 'address,undefined'): an
instrumented library needs an instrumented program.
Exit 0 pass, 1 fail, 77 skip (pkg-config missing).
"""
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def run(cmd, env=None, what=None):
    res = subprocess.run(cmd, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    if res.returncode != 0:
        print('FAIL: %s (exit %d):\n  %s\n%s' % (what or cmd[0], res.returncode,
                                                ' '.join(cmd), res.stdout.rstrip()))
        sys.exit(1)
    return res.stdout


def find(root, name):
    for d, _dirs, files in os.walk(root):
        if name in files:
            return os.path.join(d, name)
    return None


def main(argv):
    if len(argv) < 7:
        print(__doc__)
        return 2
    meson, build, consumer, version, sanitize = argv[1:6]
    cc = argv[6:]
    pkgconfig = shutil.which('pkg-config') or shutil.which('pkgconf')
    if not pkgconfig:
        print('SKIP: pkg-config is not installed')
        return SKIP

    with tempfile.TemporaryDirectory(prefix='erd-install-') as dest:
        run([meson, 'install', '-C', build, '--no-rebuild', '--quiet',
             '--destdir', dest], what='meson install --destdir')
        pc = find(dest, 'liberd.pc')
        if not pc:
            print('FAIL: meson install put no liberd.pc under ' + dest)
            return 1
        # The tools come with their man pages; file(1) magic always.
        if not find(dest, 'erd.magic'):
            print('FAIL: meson install put no erd.magic under ' + dest)
            return 1
        for tool in ('erd-encode', 'erd-decode', 'erd-info', 'erd-compare'):
            if find(dest, tool) and not find(dest, tool + '.1'):
                print('FAIL: %s is installed without its man page %s.1' % (tool, tool))
                return 1
        env = dict(os.environ)
        env.pop('LD_LIBRARY_PATH', None)   # only the installed copy may be found
        env['PKG_CONFIG_PATH'] = os.path.dirname(pc)
        env['PKG_CONFIG_SYSROOT_DIR'] = dest
        cflags = shlex.split(run([pkgconfig, '--cflags', 'liberd'], env))
        libs = shlex.split(run([pkgconfig, '--libs', 'liberd'], env))
        ver = run([pkgconfig, '--modversion', 'liberd'], env).strip()
        if ver != version:
            print('FAIL: liberd.pc says version %s, project is %s' % (ver, version))
            return 1
        incs = [f[2:] for f in cflags if f.startswith('-I')]
        libdirs = [f[2:] for f in libs if f.startswith('-L')]
        if not any(i.startswith(dest) and os.path.isfile(os.path.join(i, 'erd.h'))
                   for i in incs):
            print('FAIL: pkg-config --cflags %s does not reach the installed erd.h' % cflags)
            return 1
        libdir = next((d for d in libdirs if d.startswith(dest)), None)
        if not libdir or '-lerd' not in libs:
            print('FAIL: pkg-config --libs %s does not name the installed liberd' % libs)
            return 1

        flags = ['-std=c99', '-Wall', '-Wextra', '-Wpedantic', '-Werror']
        if sanitize not in ('', 'none'):
            flags.append('-fsanitize=' + sanitize)
        exe = os.path.join(dest, 'consumer')
        run(cc + flags + cflags + [consumer, '-o', exe] + libs +
            ['-Wl,-rpath,' + libdir], env, what='building the consumer (shared)')
        ldd = shutil.which('ldd')
        if ldd:
            out = run([ldd, exe], env)
            line = next((l for l in out.split('\n') if 'liberd' in l), '')
            if dest not in line:
                print('FAIL: the consumer does not load the installed liberd:\n' + out)
                return 1
        print(run([exe, version], env, what='running the consumer (shared)').rstrip())

        # Static: the archive instead of -lerd, plus the .pc's private deps.
        archive = os.path.join(libdir, 'liberd.a')
        if not os.path.isfile(archive):
            print('FAIL: no liberd.a installed in ' + libdir)
            return 1
        slibs = shlex.split(run([pkgconfig, '--static', '--libs', 'liberd'], env,
                                what='pkg-config --static --libs liberd'))
        slibs = [archive if f == '-lerd' else f for f in slibs]
        sexe = exe + '-static'
        run(cc + flags + cflags + [consumer, '-o', sexe] + slibs, env,
            what='building the consumer (static, pkg-config --static)')
        if ldd:
            out = subprocess.run([ldd, sexe], stdout=subprocess.PIPE,
                                 universal_newlines=True).stdout
            if 'liberd' in out:
                print('FAIL: the static consumer still loads liberd:\n' + out)
                return 1
        print(run([sexe, version], env, what='running the consumer (static)').rstrip())
    print('installed liberd %s: pkg-config, header, both libraries, man pages and magic'
          % version)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
