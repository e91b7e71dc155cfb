from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.time_frequency_response_200 import TimeFrequencyResponse200
from ...models.time_frequency_transform import TimeFrequencyTransform
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    name: str,
    *,
    transform: TimeFrequencyTransform | Unset = TimeFrequencyTransform.STFT,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_transform: str | Unset = UNSET
    if not isinstance(transform, Unset):
        json_transform = transform.value

    params["transform"] = json_transform

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/simulations/{id}/time-frequency/{name}".format(
            id=quote(str(id), safe=""),
            name=quote(str(name), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | TimeFrequencyResponse200 | None:
    if response.status_code == 200:
        response_200 = TimeFrequencyResponse200.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | TimeFrequencyResponse200]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    transform: TimeFrequencyTransform | Unset = TimeFrequencyTransform.STFT,
) -> Response[Problem | TimeFrequencyResponse200]:
    """The time-frequency map of one time-history channel, computed on demand by the model from
    the stored samples, as levels in dB re the ISO 1683 reference of the channel's quantity
    (`model::levels`; a unit without one: re 1 of the unit). `transform=stft` (default):
    the fine grid (`model::analysis::fine_map`: Hann short-time FFT, frames of a quarter of
    the record up to 512 samples, hop of an eighth of a frame, every bin up to the Nyquist
    frequency, the spectra's range). `transform=morlet`: a Morlet continuous wavelet
    transform (`model::analysis::morlet_map`: w0 = 16, 256 rows with equal ratios from
    50 Hz to the Nyquist frequency / 1.125, at most 256 time columns). The summary's
    `time_frequency` holds the STFT maps on a coarse grid; these are too large for it (about
    37 000 and 65 000 cells a channel for the reference run). Each map is computed once and
    then answered from its stored file, also after a restart (at most one computation per
    core at a time; concurrent requests for one map share its computation); the header
    `X-Rattle-Map` says which.

    Args:
        id (str):
        name (str):
        transform (TimeFrequencyTransform | Unset):  Default: TimeFrequencyTransform.STFT.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | TimeFrequencyResponse200]
    """

    kwargs = _get_kwargs(
        id=id,
        name=name,
        transform=transform,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    transform: TimeFrequencyTransform | Unset = TimeFrequencyTransform.STFT,
) -> Problem | TimeFrequencyResponse200 | None:
    """The time-frequency map of one time-history channel, computed on demand by the model from
    the stored samples, as levels in dB re the ISO 1683 reference of the channel's quantity
    (`model::levels`; a unit without one: re 1 of the unit). `transform=stft` (default):
    the fine grid (`model::analysis::fine_map`: Hann short-time FFT, frames of a quarter of
    the record up to 512 samples, hop of an eighth of a frame, every bin up to the Nyquist
    frequency, the spectra's range). `transform=morlet`: a Morlet continuous wavelet
    transform (`model::analysis::morlet_map`: w0 = 16, 256 rows with equal ratios from
    50 Hz to the Nyquist frequency / 1.125, at most 256 time columns). The summary's
    `time_frequency` holds the STFT maps on a coarse grid; these are too large for it (about
    37 000 and 65 000 cells a channel for the reference run). Each map is computed once and
    then answered from its stored file, also after a restart (at most one computation per
    core at a time; concurrent requests for one map share its computation); the header
    `X-Rattle-Map` says which.

    Args:
        id (str):
        name (str):
        transform (TimeFrequencyTransform | Unset):  Default: TimeFrequencyTransform.STFT.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | TimeFrequencyResponse200
    """

    return sync_detailed(
        id=id,
        name=name,
        client=client,
        transform=transform,
    ).parsed


async def asyncio_detailed(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    transform: TimeFrequencyTransform | Unset = TimeFrequencyTransform.STFT,
) -> Response[Problem | TimeFrequencyResponse200]:
    """The time-frequency map of one time-history channel, computed on demand by the model from
    the stored samples, as levels in dB re the ISO 1683 reference of the channel's quantity
    (`model::levels`; a unit without one: re 1 of the unit). `transform=stft` (default):
    the fine grid (`model::analysis::fine_map`: Hann short-time FFT, frames of a quarter of
    the record up to 512 samples, hop of an eighth of a frame, every bin up to the Nyquist
    frequency, the spectra's range). `transform=morlet`: a Morlet continuous wavelet
    transform (`model::analysis::morlet_map`: w0 = 16, 256 rows with equal ratios from
    50 Hz to the Nyquist frequency / 1.125, at most 256 time columns). The summary's
    `time_frequency` holds the STFT maps on a coarse grid; these are too large for it (about
    37 000 and 65 000 cells a channel for the reference run). Each map is computed once and
    then answered from its stored file, also after a restart (at most one computation per
    core at a time; concurrent requests for one map share its computation); the header
    `X-Rattle-Map` says which.

    Args:
        id (str):
        name (str):
        transform (TimeFrequencyTransform | Unset):  Default: TimeFrequencyTransform.STFT.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | TimeFrequencyResponse200]
    """

    kwargs = _get_kwargs(
        id=id,
        name=name,
        transform=transform,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    name: str,
    *,
    client: AuthenticatedClient | Client,
    transform: TimeFrequencyTransform | Unset = TimeFrequencyTransform.STFT,
) -> Problem | TimeFrequencyResponse200 | None:
    """The time-frequency map of one time-history channel, computed on demand by the model from
    the stored samples, as levels in dB re the ISO 1683 reference of the channel's quantity
    (`model::levels`; a unit without one: re 1 of the unit). `transform=stft` (default):
    the fine grid (`model::analysis::fine_map`: Hann short-time FFT, frames of a quarter of
    the record up to 512 samples, hop of an eighth of a frame, every bin up to the Nyquist
    frequency, the spectra's range). `transform=morlet`: a Morlet continuous wavelet
    transform (`model::analysis::morlet_map`: w0 = 16, 256 rows with equal ratios from
    50 Hz to the Nyquist frequency / 1.125, at most 256 time columns). The summary's
    `time_frequency` holds the STFT maps on a coarse grid; these are too large for it (about
    37 000 and 65 000 cells a channel for the reference run). Each map is computed once and
    then answered from its stored file, also after a restart (at most one computation per
    core at a time; concurrent requests for one map share its computation); the header
    `X-Rattle-Map` says which.

    Args:
        id (str):
        name (str):
        transform (TimeFrequencyTransform | Unset):  Default: TimeFrequencyTransform.STFT.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | TimeFrequencyResponse200
    """

    return (
        await asyncio_detailed(
            id=id,
            name=name,
            client=client,
            transform=transform,
        )
    ).parsed
