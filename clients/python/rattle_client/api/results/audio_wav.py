from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.audio_wav_rate_hz import AudioWavRateHz
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    id: str,
    *,
    channel: str,
    a_weighting: bool | Unset = UNSET,
    rate_hz: AudioWavRateHz | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["channel"] = channel

    params["a_weighting"] = a_weighting

    json_rate_hz: int | Unset = UNSET
    if not isinstance(rate_hz, Unset):
        json_rate_hz = rate_hz.value

    params["rate_hz"] = json_rate_hz

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/api/v1/simulations/{id}/audio.wav".format(
            id=quote(str(id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | None:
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
) -> Response[Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    channel: str,
    a_weighting: bool | Unset = UNSET,
    rate_hz: AudioWavRateHz | Unset = UNSET,
) -> Response[Problem]:
    """A channel as sound: a 16-bit mono PCM WAV at 48 kHz (or 44.1 kHz).

     The channel's signal over the recorded window (the simulated duration less the
    transient), mean removed, optionally A-weighted, resampled by Kaiser-windowed sinc
    interpolation, faded over 10 ms at both ends, its largest sample at -1 dBFS, played at
    real time. `housing` is the sum of every bearing force (every component in its shaft's
    frame): a proxy without any transfer path to the housing surface or the air.
    `X-Rattle-Full-Scale` gives the physical value of full scale in `X-Rattle-Unit`.

    Args:
        id (str):
        channel (str):
        a_weighting (bool | Unset):
        rate_hz (AudioWavRateHz | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        channel=channel,
        a_weighting=a_weighting,
        rate_hz=rate_hz,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    channel: str,
    a_weighting: bool | Unset = UNSET,
    rate_hz: AudioWavRateHz | Unset = UNSET,
) -> Problem | None:
    """A channel as sound: a 16-bit mono PCM WAV at 48 kHz (or 44.1 kHz).

     The channel's signal over the recorded window (the simulated duration less the
    transient), mean removed, optionally A-weighted, resampled by Kaiser-windowed sinc
    interpolation, faded over 10 ms at both ends, its largest sample at -1 dBFS, played at
    real time. `housing` is the sum of every bearing force (every component in its shaft's
    frame): a proxy without any transfer path to the housing surface or the air.
    `X-Rattle-Full-Scale` gives the physical value of full scale in `X-Rattle-Unit`.

    Args:
        id (str):
        channel (str):
        a_weighting (bool | Unset):
        rate_hz (AudioWavRateHz | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem
    """

    return sync_detailed(
        id=id,
        client=client,
        channel=channel,
        a_weighting=a_weighting,
        rate_hz=rate_hz,
    ).parsed


async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    channel: str,
    a_weighting: bool | Unset = UNSET,
    rate_hz: AudioWavRateHz | Unset = UNSET,
) -> Response[Problem]:
    """A channel as sound: a 16-bit mono PCM WAV at 48 kHz (or 44.1 kHz).

     The channel's signal over the recorded window (the simulated duration less the
    transient), mean removed, optionally A-weighted, resampled by Kaiser-windowed sinc
    interpolation, faded over 10 ms at both ends, its largest sample at -1 dBFS, played at
    real time. `housing` is the sum of every bearing force (every component in its shaft's
    frame): a proxy without any transfer path to the housing surface or the air.
    `X-Rattle-Full-Scale` gives the physical value of full scale in `X-Rattle-Unit`.

    Args:
        id (str):
        channel (str):
        a_weighting (bool | Unset):
        rate_hz (AudioWavRateHz | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem]
    """

    kwargs = _get_kwargs(
        id=id,
        channel=channel,
        a_weighting=a_weighting,
        rate_hz=rate_hz,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    channel: str,
    a_weighting: bool | Unset = UNSET,
    rate_hz: AudioWavRateHz | Unset = UNSET,
) -> Problem | None:
    """A channel as sound: a 16-bit mono PCM WAV at 48 kHz (or 44.1 kHz).

     The channel's signal over the recorded window (the simulated duration less the
    transient), mean removed, optionally A-weighted, resampled by Kaiser-windowed sinc
    interpolation, faded over 10 ms at both ends, its largest sample at -1 dBFS, played at
    real time. `housing` is the sum of every bearing force (every component in its shaft's
    frame): a proxy without any transfer path to the housing surface or the air.
    `X-Rattle-Full-Scale` gives the physical value of full scale in `X-Rattle-Unit`.

    Args:
        id (str):
        channel (str):
        a_weighting (bool | Unset):
        rate_hz (AudioWavRateHz | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem
    """

    return (
        await asyncio_detailed(
            id=id,
            client=client,
            channel=channel,
            a_weighting=a_weighting,
            rate_hz=rate_hz,
        )
    ).parsed
